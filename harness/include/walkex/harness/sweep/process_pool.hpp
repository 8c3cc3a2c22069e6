// Runs jobs as child processes forked from this one, at most N at a time, each in its own process
// group with a wall-time limit: a hung child is killed (timeout), one that dies on a signal is a
// crash, and the pool goes on. SIGINT and SIGTERM to this process stop it cleanly: no new child
// starts, the running ones are terminated (SIGTERM, then SIGKILL after a grace period), and run()
// returns what finished before.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace walkex::harness::sweep {

struct Job {
  std::int64_t id = 0;
  /// What the child runs, forked without exec: its own process, without loading the program
  /// again (19 ms of dynamic loading per `walkex` start). Its return value is the exit code; an
  /// exception gives "walkex: error: …" on stderr and exit code 1, as `walkex` itself.
  std::function<int()> body;
  std::string stdout_path, stderr_path;
  double timeout_s = 600.0;
};

struct JobOutcome {
  std::int64_t id = 0;
  enum class End { kExited, kSignalled, kTimedOut } end = End::kExited;
  int code = 0;  ///< the exit code, or the signal's number
  double wall_s = 0.0;
};

/// Runs `jobs` on `workers` processes; `on_end` is called in this thread as each ends (not for
/// those the stop terminated). Returns the signal that stopped the pool, 0 when all ran.
int runPool(const std::vector<Job>& jobs, int workers,
            const std::function<void(const Job&, const JobOutcome&)>& on_end,
            const std::function<void()>& on_tick = {});

/// The last `bytes` of a file (a child's stderr), "" when it cannot be read.
std::string fileTail(const std::string& path, std::size_t bytes = 2000);
/// This program's own path (/proc/self/exe).
std::string selfExecutable();

}  // namespace walkex::harness::sweep
