// One tick of the field runner's control loop: the closed loop's tick (closed_loop.hpp) on the
// machine over CAN, with the filter's state checked before the controller may act on it, the row
// it logs (log_schema.hpp: the core columns and the real-time group), and the checks that end a
// maneuver. Allocates nothing after its first ticks (the row goes into a fixed ring for the
// logging thread); the periodic timing around it is the runner's (field_command.hpp).
#pragma once

#include <string>
#include <vector>

#include "walkex/can/can_interface.hpp"
#include "walkex/control/controller.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
#include "walkex/control/reference/reference_clock.hpp"
#include "walkex/harness/closed_loop.hpp"
#include "walkex/harness/log_schema.hpp"
#include "walkex/harness/spsc_ring.hpp"
#include "walkex/harness/state_sources.hpp"
#include "walkex/interface/reference.hpp"

namespace walkex::harness {

/// Why a maneuver ends. The exit code of `walkex field` follows it (fieldExitCode).
enum class StopReason { kNone, kPlanEnd, kOperatorStop, kEstop, kEstimatorFailure, kWatchdog };
const char* toString(StopReason r);

struct FieldLoopOptions {
  /// The estimate counts as failed beyond this position σ (m) or when it is not finite.
  double max_position_sigma_m = 0.5;
  /// The reference clock (controller.yaml's reference_pace): the plan waits for a base that falls
  /// behind, as in `walkex run`.
  control::PaceConfig pace;
  double period_s =
      0.01;  ///< the loop's control period: what the reference clock advances per tick
};

class FieldLoop {
 public:
  FieldLoop(const model::Model& model, can::CanInterface& bus, control::TsifEstimator& estimator,
            control::Controller& controller, const interface::Reference& reference,
            SpscRing<LogRow>& log, FieldLoopOptions options = {});
  /// One control tick at maneuver time t (the loop's; the reference is sampled on its clock,
  /// logged as ref_time_s), `now` on the bus's clock; `late_s` how late the tick woke (logged).
  /// `stop_signal`: SIGINT/SIGTERM came. Returns why the maneuver must end now, kNone to go on.
  StopReason tick(double t, double now, double late_s, bool stop_signal);
  /// A tick of the controlled stop: the bus interface's safe hold (posture held, wheels braked).
  void holdTick(double t, double now, double late_s);
  /// log.csv's header for this model: the core columns and the real-time group.
  static std::vector<std::string> columns(const model::Model& model);
  const interface::EstimatedState& lastEstimate() const { return loop_.state(); }
  /// The controller's last tick time and the estimator's, µs.
  double controllerUs() const { return controller_us_; }
  double estimatorUs() const { return source_.lastUs(); }

 private:
  void log(double t, double now, double late_s, double est_us, bool hold);

  can::CanInterface& bus_;
  SpscRing<LogRow>& ring_;
  FilterStateSource source_;
  ClosedLoop loop_;
  size_t columns_;
  double controller_us_ = 0.0;
  LogRow row_;
};

}  // namespace walkex::harness
