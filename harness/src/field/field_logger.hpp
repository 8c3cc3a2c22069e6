// The field runner's logging thread: drains the control loop's rings into log.csv and the
// candump-format can.log as the run goes (a killed run keeps what was logged up to a fraction of
// a second before), and prints progress. Formatting and disk writes happen here, never in the loop.
#pragma once

#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "walkex/can/frame.hpp"
#include "walkex/harness/log_schema.hpp"
#include "walkex/harness/spsc_ring.hpp"

namespace walkex::harness {

class FieldLogger {
 public:
  /// Opens both files (throws std::runtime_error naming the file when it cannot) and writes the
  /// CSV header; the thread starts at once.
  FieldLogger(const std::string& log_csv, const std::string& can_log,
              const std::vector<std::string>& columns, SpscRing<LogRow>& rows,
              SpscRing<can::Frame>& frames, bool progress, double plan_end_s,
              double can_epoch_offset);
  ~FieldLogger();
  FieldLogger(const FieldLogger&) = delete;
  FieldLogger& operator=(const FieldLogger&) = delete;
  /// Drains what is left, closes the files, joins the thread.
  void finish();
  long rowsWritten() const { return rows_written_.load(); }
  long framesWritten() const { return frames_written_.load(); }

 private:
  void run();
  bool drain();

  std::FILE* csv_ = nullptr;
  std::FILE* can_ = nullptr;
  SpscRing<LogRow>& rows_;
  SpscRing<can::Frame>& frames_;
  size_t columns_;
  std::string line_;  // the row being formatted
  bool progress_;
  double can_epoch_offset_ = 0.0;  // the bus clock → epoch seconds (candump_log.hpp)
  double plan_end_s_, next_progress_s_ = 10.0;
  std::atomic<bool> stop_{false};
  std::atomic<long> rows_written_{0}, frames_written_{0};
  std::thread thread_;
};

}  // namespace walkex::harness
