#include "field_logger.hpp"

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "walkex/can/candump_log.hpp"

namespace walkex::harness {
namespace {

std::FILE* openOrThrow(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  return f;
}

}  // namespace

FieldLogger::FieldLogger(const std::string& log_csv, const std::string& can_log,
                         const std::vector<std::string>& columns, SpscRing<LogRow>& rows,
                         SpscRing<can::Frame>& frames, bool progress, double plan_end_s,
                         double can_epoch_offset)
    : rows_(rows),
      frames_(frames),
      columns_(columns.size()),
      progress_(progress),
      can_epoch_offset_(can_epoch_offset),
      plan_end_s_(plan_end_s) {
  csv_ = openOrThrow(log_csv);
  can_ = openOrThrow(can_log);
  std::fputs(csvHeader(columns).c_str(), csv_);
  thread_ = std::thread([this] { run(); });
}

FieldLogger::~FieldLogger() { finish(); }

void FieldLogger::finish() {
  if (thread_.joinable()) {
    stop_.store(true);
    thread_.join();
  }
  if (csv_) std::fclose(csv_), csv_ = nullptr;
  if (can_) std::fclose(can_), can_ = nullptr;
}

bool FieldLogger::drain() {
  bool any = false;
  LogRow row;
  while (rows_.pop(row)) {
    any = true;
    line_.clear();
    appendCsvRow(row, columns_, line_);
    std::fputs(line_.c_str(), csv_);
    rows_written_.fetch_add(1);
    if (progress_ && row.n > 0 && row.v[0] >= next_progress_s_) {
      std::fprintf(stderr, "walkex field: %.0f / %.0f s\n", row.v[0], plan_end_s_);
      next_progress_s_ += 10.0;
    }
  }
  can::Frame f;
  while (frames_.pop(f)) {
    any = true;
    const std::string line = can::candumpLine(f, "can", can_epoch_offset_);
    std::fputs(line.c_str(), can_);
    std::fputc('\n', can_);
    frames_written_.fetch_add(1);
  }
  return any;
}

void FieldLogger::run() {
  auto last_flush = std::chrono::steady_clock::now();
  while (!stop_.load()) {
    if (!drain()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush > std::chrono::milliseconds(200)) {
      std::fflush(csv_);
      std::fflush(can_);
      last_flush = now;
    }
  }
  drain();
  std::fflush(csv_);
  std::fflush(can_);
}

}  // namespace walkex::harness
