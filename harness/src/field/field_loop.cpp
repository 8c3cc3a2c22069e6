#include "walkex/harness/field_loop.hpp"

#include "../output.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "walkex/model/so3.hpp"

namespace walkex::harness {
const char* toString(StopReason r) {
  switch (r) {
    case StopReason::kNone: return "none";
    case StopReason::kPlanEnd: return "plan_end";
    case StopReason::kOperatorStop: return "operator_stop";
    case StopReason::kEstop: return "estop";
    case StopReason::kEstimatorFailure: return "estimator_failure";
    case StopReason::kWatchdog: return "watchdog";
  }
  return "?";
}

FieldLoop::FieldLoop(const model::Model& model, can::CanInterface& bus, control::TsifEstimator& estimator,
                     control::Controller& controller, const interface::Reference& reference, SpscRing<FieldRow>& log,
                     FieldLoopOptions options)
    : model_(model), bus_(bus), estimator_(estimator), controller_(controller), reference_(reference), ring_(log),
      o_(options), clock_(reference, options.pace, reference.startTime(), &model), m_(model), command_(model), ref_(model) {
  if (static_cast<int>(columns(model).size()) > FieldRow::kMaxColumns) throw std::logic_error("FieldRow: too many columns");
}

std::vector<std::string> FieldLoop::columns(const model::Model& model) {
  std::vector<std::string> c = {"time_s",    "mono_s",     "base_x_m",   "base_y_m",     "base_z_m",    "roll_rad",
                                "pitch_rad", "yaw_rad",    "ref_x_m",    "ref_y_m",      "ref_z_m",     "ref_roll_rad",
                                "ref_pitch_rad", "ref_yaw_rad", "tick_us", "wbc_us",     "est_us",      "late_us",
                                "est_sigma_pos_m", "link",  "hold"};
  for (const model::Joint& j : model.joints()) c.push_back("q_" + j.name);
  for (const model::Joint& j : model.joints()) c.push_back("cmd_" + j.name);
  for (const char* l : interface::kLegNames) c.push_back(std::string("stance_") + l);
  c.push_back("ref_time_s");  // the reference clock: the plan's time, and its pace
  c.push_back("pace");
  return c;
}

StopReason FieldLoop::tick(double t, double now, double late_s, bool stop_signal) {
  bus_.read(m_);
  clock_.sample(ref_);
  const auto e0 = std::chrono::steady_clock::now();
  est_ = &estimator_.update(m_, ref_.stance, now);
  estimator_us_ = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - e0).count();
  const interface::EstimatedState& est = *est_;
  const double sigma = std::sqrt(est.covariance.block<3, 3>(0, 0).diagonal().maxCoeff());
  const bool est_ok = est.valid && est.position.allFinite() && est.linear_velocity.allFinite() && std::isfinite(sigma) &&
                      sigma <= o_.max_position_sigma_m;
  StopReason stop = StopReason::kNone;
  if (!est_ok) {
    stop = StopReason::kEstimatorFailure;  // no controller tick on a state that is not there
  } else {
    clock_.pace(est.position, est.linear_velocity, m_.joint_position, m_.joint_velocity, t, o_.period_s, ref_);
    controller_.tick(m_, est, ref_, t, command_);
    controller_us_ = controller_.timing().total_us;
  }
  bus_.write(command_);  // (after a failed estimate: the last command; the runner stops the machine next)
  log(t, now, late_s, estimator_us_, false);
  if (stop != StopReason::kNone) return stop;
  if (stop_signal) return StopReason::kOperatorStop;
  if (bus_.estopPressed()) return StopReason::kEstop;
  if (bus_.link() == can::LinkState::kSafeStop) return StopReason::kWatchdog;
  if (clock_.finished()) return StopReason::kPlanEnd;
  return StopReason::kNone;
}

void FieldLoop::holdTick(double t, double now, double late_s) {
  bus_.requestSafeStop();
  bus_.read(m_);
  bus_.write(command_);  // replaced by the interface's safe hold
  log(t, now, late_s, 0.0, true);
}

void FieldLoop::log(double t, double now, double late_s, double est_us, bool hold) {
  FieldRow& r = row_;
  int n = 0;
  const interface::EstimatedState& est = *est_;
  const Eigen::Vector3d rpy = rollPitchYaw(est.orientation.toRotationMatrix()), rpy_ref = baseRollPitchYaw(ref_.q);
  r.v[n++] = t;
  r.v[n++] = now;
  for (int i = 0; i < 3; ++i) r.v[n++] = est.position[i];
  for (int i = 0; i < 3; ++i) r.v[n++] = rpy[i];
  for (int i = 0; i < 3; ++i) r.v[n++] = ref_.q[i];
  for (int i = 0; i < 3; ++i) r.v[n++] = rpy_ref[i];
  r.v[n++] = hold ? 0.0 : controller_.timing().total_us;
  r.v[n++] = hold ? 0.0 : controller_.timing().wbc_us;
  r.v[n++] = est_us;
  r.v[n++] = 1e6 * late_s;
  r.v[n++] = std::sqrt(est.covariance.block<3, 3>(0, 0).diagonal().maxCoeff());
  r.v[n++] = static_cast<double>(static_cast<int>(bus_.link()));
  r.v[n++] = hold ? 1.0 : 0.0;
  for (int i = 0; i < model_.nJoints(); ++i) r.v[n++] = m_.joint_position[i];
  for (int i = 0; i < model_.nJoints(); ++i) r.v[n++] = command_.value[i];
  for (int l = 0; l < interface::kLegs; ++l) r.v[n++] = ref_.stance[l] ? 1.0 : 0.0;
  r.v[n++] = ref_.plan_t;
  r.v[n++] = ref_.pace;
  r.n = n;
  ring_.push(r);
}

}  // namespace walkex::harness
