// SIGINT / SIGTERM as a request to stop, for the field processes: the handler only records the
// signal; the loop polls it and stops in a controlled way.
#pragma once

namespace walkex::harness {

/// Installs the handlers (once per process).
void installStopSignals();
/// 0 while none came, else the first signal's number.
int stopSignal();
/// For tests: forget a recorded signal.
void clearStopSignal();

}  // namespace walkex::harness
