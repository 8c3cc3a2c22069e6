#include "staged_output.hpp"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace walkex::harness {
namespace fs = std::filesystem;

namespace {

/// Whether `dir` may be replaced: it does not exist, or is a folder that is empty or holds an
/// earlier output (`marker`).
void checkReplaceable(const fs::path& dir, const std::string& marker, const std::string& option) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (ec || !fs::exists(st)) return;
  if (!fs::is_directory(st))
    throw std::invalid_argument(option + ": " + dir.string() + " exists and is not a folder");
  if (fs::is_empty(dir, ec) || fs::exists(dir / marker)) return;
  throw std::invalid_argument(option + ": " + dir.string() + " holds files but no " + marker +
                              ": not an earlier output, so it is not replaced (choose another)");
}

}  // namespace

StagedOutputDir::StagedOutputDir(std::string out_dir, std::string marker, std::string option)
    : out_(std::move(out_dir)), marker_(std::move(marker)), option_(std::move(option)) {
  const fs::path out = fs::path(out_).lexically_normal();
  if (out.empty() || out == "." || out == ".." || out == out.root_path())
    throw std::invalid_argument(option_ + ": '" + out_ + "' is not a folder that can be replaced");
  checkReplaceable(out, marker_, option_);
  const fs::path parent = fs::absolute(out).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  staging_ = (parent / ("." + out.filename().string() + ".partial-" + std::to_string(::getpid())))
                 .string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec)
    throw std::invalid_argument(option_ + ": " + out_ + ": cannot be written (" +
                                (ec ? ec.message() : std::string("create failed")) + ")");
}

StagedOutputDir::~StagedOutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedOutputDir::commit() {
  const fs::path out = fs::path(out_);
  checkReplaceable(out, marker_, option_);  // as it is now, not as it was at the start
  const std::string old = staging_ + ".old";
  std::error_code ec;
  fs::remove_all(old, ec);
  if (fs::exists(out)) fs::rename(out, old);
  fs::rename(staging_, out);
  committed_ = true;
  fs::remove_all(old, ec);
}

}  // namespace walkex::harness
