// One tick of the field runner's control loop, and the row it logs: measurement in, state
// estimate, reference sample, controller, command out; then the checks that end a maneuver.
// Allocates nothing after its first ticks (the row goes into a fixed ring for the logging
// thread); the periodic timing around it is the runner's (field_command.hpp).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "walkex/can/can_interface.hpp"
#include "walkex/control/controller.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
#include "walkex/harness/spsc_ring.hpp"
#include "walkex/control/reference/reference_clock.hpp"
#include "walkex/interface/reference.hpp"

namespace walkex::harness {

/// Why a maneuver ends. The exit code of `walkex field` follows it (fieldExitCode).
enum class StopReason { kNone, kPlanEnd, kOperatorStop, kEstop, kEstimatorFailure, kWatchdog };
const char* toString(StopReason r);

/// A log.csv row, fixed size so the loop can hand it over without allocating.
struct FieldRow {
  static constexpr int kMaxColumns = 128;
  std::array<double, kMaxColumns> v{};
  int n = 0;
};

struct FieldLoopOptions {
  /// The estimate counts as failed beyond this position σ (m) or when it is not finite.
  double max_position_sigma_m = 0.5;
  /// The reference clock (controller.yaml's reference_pace): the plan waits for a base that falls
  /// behind, as in `walkex run`.
  control::PaceConfig pace;
  double period_s = 0.01;  ///< the loop's control period: what the reference clock advances per tick
};

class FieldLoop {
 public:
  FieldLoop(const model::Model& model, can::CanInterface& bus, control::TsifEstimator& estimator,
            control::Controller& controller, const interface::Reference& reference, SpscRing<FieldRow>& log,
            FieldLoopOptions options = {});
  /// One control tick at maneuver time t (the loop's; the reference is sampled on its clock,
  /// logged as ref_time_s), `now` on the bus's clock; `late_s`
  /// how late the tick woke (logged). `stop_signal`: SIGINT/SIGTERM came. Returns why the
  /// maneuver must end now, kNone to go on.
  StopReason tick(double t, double now, double late_s, bool stop_signal);
  /// A tick of the controlled stop: the bus interface's safe hold (posture held, wheels braked).
  void holdTick(double t, double now, double late_s);
  /// log.csv's header for this model (the harness's column names where they mean the same).
  static std::vector<std::string> columns(const model::Model& model);
  const interface::EstimatedState& lastEstimate() const { return *est_; }
  /// The controller's last tick time and the estimator's, µs.
  double controllerUs() const { return controller_us_; }
  double estimatorUs() const { return estimator_us_; }

 private:
  void log(double t, double now, double late_s, double est_us, bool hold);

  const model::Model& model_;
  can::CanInterface& bus_;
  control::TsifEstimator& estimator_;
  control::Controller& controller_;
  const interface::Reference& reference_;
  SpscRing<FieldRow>& ring_;
  FieldLoopOptions o_;
  control::ReferenceClock clock_;
  interface::Measurement m_;
  interface::Command command_;
  interface::ReferencePoint ref_;
  interface::EstimatedState hold_est_;
  const interface::EstimatedState* est_ = &hold_est_;
  double controller_us_ = 0.0, estimator_us_ = 0.0;
  FieldRow row_;
};

}  // namespace walkex::harness
