// A command's output folder written as a whole. The files go to a staging folder beside it,
// created at once (so an unwritable --out fails before any work), and replace the folder when the
// work is done: a reused --out holds exactly one run, never a stale file of an earlier one. An
// existing folder is replaced only when it holds nothing or an earlier output (its marker file,
// e.g. run.json), so a mistyped --out never deletes someone's folder. Without commit() (an
// exception) the staging folder is removed and --out is left as it was.
#pragma once

#include <string>

namespace walkex::harness {

class StagedOutputDir {
 public:
  /// Throws naming `option` and the folder when --out cannot be replaced or written.
  StagedOutputDir(std::string out_dir, std::string marker, std::string option = "--out");
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  /// Where to write until commit().
  const std::string& path() const { return staging_; }
  /// Moves the staged files into place (the earlier folder, if any, goes).
  void commit();

 private:
  std::string out_, marker_, option_, staging_;
  bool committed_ = false;
};

}  // namespace walkex::harness
