// The clock of the transports that talk to the outside world: CLOCK_MONOTONIC in seconds.
#pragma once

#include <ctime>

namespace walkex::can {

inline double monotonicSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace walkex::can
