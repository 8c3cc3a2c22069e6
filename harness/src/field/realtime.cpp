#include "walkex/harness/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace walkex::harness {

RealtimeStatus enterRealtime(int priority) {
  RealtimeStatus s;
  s.priority = priority;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    s.memory_locked = true;
  } else {
    s.warning += std::string("mlockall refused (") + std::strerror(errno) +
                 "): pages may fault in the loop; ";
  }
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (rc == 0) {
    s.fifo = true;
  } else {
    s.warning += std::string("SCHED_FIFO refused (") + std::strerror(rc) +
                 "): normal scheduling, expect more jitter; ";
  }
  if (!s.warning.empty())
    s.warning += "run as root or grant CAP_SYS_NICE and CAP_IPC_LOCK for real-time scheduling";
  return s;
}

double monotonicNow() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

PeriodicDeadlines::PeriodicDeadlines(double start_s, double period_s, double spin_s)
    : start_(start_s), period_(period_s), spin_(std::clamp(spin_s, 0.0, period_s)) {}

double PeriodicDeadlines::waitFor(long k) const {
  const double d = deadline(k) - spin_;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(std::floor(d));
  ts.tv_nsec = static_cast<long>((d - std::floor(d)) * 1e9);
  if (ts.tv_nsec >= 1000000000L) ts.tv_sec += 1, ts.tv_nsec -= 1000000000L;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  const double due = deadline(k);
  double now = monotonicNow();
  while (now < due) now = monotonicNow();
  return now - due;
}

}  // namespace walkex::harness
