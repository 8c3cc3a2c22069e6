// What a periodic real-time loop needs from the OS: memory locked and SCHED_FIFO when the process
// may (root, CAP_SYS_NICE / CAP_IPC_LOCK, or rlimits that allow it) — normal scheduling with a
// warning when not — and absolute deadlines on CLOCK_MONOTONIC, so that a late tick does not push
// every later one (clock_nanosleep with TIMER_ABSTIME).
#pragma once

#include <ctime>
#include <string>

namespace walkex::harness {

struct RealtimeStatus {
  bool memory_locked = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  bool fifo = false;           ///< the calling thread runs SCHED_FIFO at `priority`
  int priority = 0;
  std::string warning;  ///< what was refused, and why (empty when both succeeded)
};

/// For the calling thread. Never fails: what is not permitted is reported in `warning`.
RealtimeStatus enterRealtime(int priority);

/// CLOCK_MONOTONIC in seconds (the clock of the UDP and SocketCAN transports).
double monotonicNow();

/// Ticks at absolute deadlines start + k·period.
///
/// `spin_s`: sleep only until that long before each deadline, then poll the clock. An idle CPU
/// wakes slowly — from a deep C-state, or, in a virtual machine, a halted vCPU the host must
/// schedule again (measured here: p99 1.5 ms sleeping, 0.1 ms with the vCPU kept busy;
/// docs/field.md) — so the wake-up latency is paid before the deadline instead of after it, for
/// spin_s / period of a core.
class PeriodicDeadlines {
 public:
  PeriodicDeadlines(double start_s, double period_s, double spin_s = 0.0);
  /// Waits until tick k's deadline; returns how late it woke (s, ≥ 0).
  double waitFor(long k) const;
  double deadline(long k) const { return start_ + period_ * static_cast<double>(k); }
  double period() const { return period_; }

 private:
  double start_, period_, spin_;
};

}  // namespace walkex::harness
