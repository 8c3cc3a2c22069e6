// `walkex field --bus socketcan:IF|udp:ADDR:PORT --plan DIR|--maneuver NAME [--dry-run] [--yes]`:
// the real-time control executive that drives the machine (or `walkex ecu-sim`) over CAN.
//
//   1. listens to the bus for --preflight seconds (nothing sent): heartbeats, signals, the state
//      estimator's start-up alignment;
//   2. builds the reference (the plan, or a scripted maneuver from where the machine stands) and
//      prints the go/no-go table; a no-go exits 4 with a one-line reason;
//   3. waits for the operator's "yes" (--yes for scripted runs; anything else exits 5), listens
//      once more and re-checks;
//   4. runs the loop at the control rate on absolute CLOCK_MONOTONIC deadlines (SCHED_FIFO and
//      mlockall when permitted), allocation-free, logging through lock-free rings;
//   5. stops on plan end, SIGINT/SIGTERM, the operator's e-stop, estimator failure or a lost
//      link: the controlled stop (posture held, wheels braked) for --stop-hold seconds; logs
//      flushed; run.json says why, and so does the exit code (fieldExitCode).
//
// Writes to --out: run.json, log.csv, can.log (candump -l), reference.csv (the reference run).
// docs/field.md has the details.
#pragma once

#include <string>

#include "walkex/harness/field_loop.hpp"
#include "walkex/harness/preflight.hpp"

namespace walkex::harness {

struct FieldCommand {
  std::string bus = "udp:127.0.0.1:29000";
  std::string plan_dir;  ///< a `walkex plan` output folder (its plan.csv)
  std::string maneuver;  ///< or a scripted maneuver: a scenario file or a name in assets/scenarios
  bool dry_run = false;  ///< everything but sending: the commands go to can.log only
  bool yes = false;      ///< no operator prompt
  std::string out_dir = "field_out";
  double preflight_s = 2.0;
  double stop_hold_s = 0.5;
  int priority = 80;       ///< SCHED_FIFO priority of the loop
  double spin_s = 0.0005;  ///< wake this long before each deadline and poll (PeriodicDeadlines)
  PreflightLimits limits;
  bool progress = true;
};

/// Exit codes of `walkex field`.
enum FieldExit : int {
  kFieldPlanEnd = 0,
  kFieldError = 1,
  kFieldNoGo = 4,
  kFieldDeclined = 5,
  kFieldOperatorStop = 10,
  kFieldEstop = 11,
  kFieldEstimatorFailure = 12,
  kFieldLinkLost = 13,
};
int fieldExitCode(StopReason reason);

struct FieldOutcome {
  int exit_code = kFieldError;
  std::string reason;  ///< one line: why it ended (or why it did not start); run.json has the rest
};

/// Runs it; throws on bad inputs before anything is sent (nothing written then).
FieldOutcome runField(const FieldCommand& cmd);

}  // namespace walkex::harness
