// `walkex sweep submit FILE --slurm`: the sweep as a Slurm job array, one array task per shard
// (SLURM_ARRAY_TASK_ID → --shard K/N, each shard in OUT/shard-K with --resume, so a requeued
// task finishes what it started), and a merge job that runs when every task ended well
// (--dependency=afterok). The sweep file is read and every sample checked before anything is
// submitted. docs/sweep.md says what a real cluster needs (a shared filesystem for OUT, the
// binary and its assets).
#pragma once

#include <iosfwd>
#include <string>

namespace walkex::harness::sweep {

struct SubmitCommand {
  std::string file;
  std::string out_dir = "sweep_out";
  int shards = 0;        ///< 0: one per 10 samples, at most 100
  int max_parallel = 0;  ///< the array's %M: at most M tasks at once (0: no limit)
  int cpus_per_task = 2;
  std::string partition;
  std::string time_limit;  ///< sbatch --time (e.g. 2:00:00); "" → the partition's default
  bool dry_run = false;
  std::string sbatch = "sbatch";  ///< the sbatch program
};

struct SbatchScripts {
  std::string shards, merge;
  int shard_count = 0;
};
SbatchScripts sbatchScripts(const SubmitCommand& cmd);

/// Writes OUT/slurm/{shards,merge}.sbatch and submits them (or prints them: dry_run). Returns 0.
int submitSweep(const SubmitCommand& cmd, std::ostream& os);

}  // namespace walkex::harness::sweep
