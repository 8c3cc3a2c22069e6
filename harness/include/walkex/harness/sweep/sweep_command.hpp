// `walkex sweep FILE [-j N] [--shard K/N] [--out DIR] [--resume]`: every sample of a sweep file
// (or of one shard of it) run by `walkex run` in a pool of worker processes, and the results
// (results.hpp) written and reported. Also `sweep merge` (shards into one result) and the
// Slurm job array of `sweep submit` (slurm.hpp).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace walkex::harness::sweep {

struct SweepCommand {
  std::string file;
  int jobs = 0;  ///< 0: one per core
  std::string shard = "0/1";
  std::string out_dir = "sweep_out";
  bool resume = false;
  /// Progress: "auto" (a bar on a terminal, a line per run otherwise), "bar", "lines", "none".
  std::string progress = "auto";
  bool html_report = true;  ///< report.html at the end (walkex report)
};

/// Runs it; the report goes to `out`. Returns 0 when every sample of the shard finished (passed
/// or not), 128 + the signal when SIGINT/SIGTERM stopped it (what finished is written). Throws
/// for bad input before anything is written.
int runSweep(const SweepCommand& cmd, std::ostream& out);

/// `walkex sweep merge DIR… --out DIR`: the shards' records as one sweep's results.
int mergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                std::ostream& out);

}  // namespace walkex::harness::sweep
