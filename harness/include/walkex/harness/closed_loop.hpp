// The closed loop's one tick, shared by `walkex run` (the twin, directly or behind the emulated
// CAN bus, stepped as fast as it goes), `walkex field` (the machine over CAN, between real-time
// deadlines) and the sweeps built on run: read → reference clock → state → pace → controller →
// write. What differs between them is outside the tick: where the state comes from
// (StateSource), who lets time pass (advance(), or the field runner's deadlines), and what is
// logged beside the core columns (log_schema.hpp).
//
// Allocates nothing per tick. Keeps references to everything it is given. Not copyable.
#pragma once

#include <array>
#include <functional>

#include <Eigen/Core>

#include "walkex/control/controller.hpp"
#include "walkex/control/reference/reference_clock.hpp"
#include "walkex/harness/log_schema.hpp"
#include "walkex/interface/estimated_state.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/interface/robot_interface.hpp"

namespace walkex::harness {

/// Where the controller's base state comes from each tick.
class StateSource {
 public:
  virtual ~StateSource() = default;
  /// The state for this tick from the measurement, the reference's stance and the estimator's
  /// clock `t`.
  virtual const interface::EstimatedState& update(const interface::Measurement& m,
                                                  const std::array<bool, interface::kLegs>& stance,
                                                  double t) = 0;
  /// Whether the last update's state may be acted on (false: the controller does not tick).
  virtual bool usable() const = 0;
  /// How long the last update took, µs (0 where it is not measured).
  virtual double lastUs() const = 0;
};

class ClosedLoop {
 public:
  /// `period_s`: the control period, what the reference clock advances per tick; `t0`: the time
  /// of the first tick (the reference clock starts there).
  ClosedLoop(const model::Model& model, interface::RobotInterface& robot, StateSource& state,
             control::Controller& controller, const interface::Reference& reference,
             const control::PaceConfig& pace, double period_s, double t0);
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// Called on the measurement right after each read (the harness's truth channel when the
  /// robot is a bus whose frames carry none).
  void setAfterRead(std::function<void(interface::Measurement&)> hook) {
    after_read_ = std::move(hook);
  }

  /// One tick at controller time `t`; `estimator_t` is the state source's clock (the run's time,
  /// or the bus's monotonic clock). False when the state was not usable: the controller did not
  /// tick and the last command went out again.
  bool tick(double t, double estimator_t);
  /// A tick of a controlled stop: measurement in, the held command out (the interface decides
  /// what the machine does with it).
  void holdTick();
  /// Lets one control period pass on the robot (the twin simulates it).
  void advance() { robot_.advance(period_); }

  /// The core columns of this tick (logColumns' kCore) for the configuration `q`: the truth
  /// where the harness has one, estimatedQ() on the machine. `hold`: a holdTick (no controller
  /// timing).
  void logCore(LogRow& row, double t, const Eigen::VectorXd& q, bool hold) const;
  /// The base from the last state, the joints from the encoders (NaN without one).
  const Eigen::VectorXd& estimatedQ();

  const interface::Measurement& measurement() const { return m_; }
  const interface::Command& command() const { return command_; }
  const interface::ReferencePoint& referencePoint() const { return ref_; }
  const interface::EstimatedState& state() const { return *state_; }
  const control::ReferenceClock& clock() const { return clock_; }
  const control::Controller& controller() const { return controller_; }
  double period() const { return period_; }

 private:
  const model::Model& model_;
  interface::RobotInterface& robot_;
  StateSource& source_;
  control::Controller& controller_;
  control::ReferenceClock clock_;
  double period_;
  std::function<void(interface::Measurement&)> after_read_;
  interface::Measurement m_;
  interface::Command command_;
  interface::ReferencePoint ref_;
  interface::EstimatedState no_state_;
  const interface::EstimatedState* state_ = &no_state_;
  Eigen::VectorXd q_estimated_;
};

}  // namespace walkex::harness
