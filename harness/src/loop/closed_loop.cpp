#include "walkex/harness/closed_loop.hpp"

#include <cmath>

#include "../output.hpp"

namespace walkex::harness {

ClosedLoop::ClosedLoop(const model::Model& model, interface::RobotInterface& robot,
                       StateSource& state, control::Controller& controller,
                       const interface::Reference& reference, const control::PaceConfig& pace,
                       double period_s, double t0)
    : model_(model),
      robot_(robot),
      source_(state),
      controller_(controller),
      clock_(reference, pace, t0, &model),
      period_(period_s),
      m_(model),
      command_(model),
      ref_(model),
      q_estimated_(Eigen::VectorXd::Zero(model.nq())) {}

bool ClosedLoop::tick(double t, double estimator_t) {
  robot_.read(m_);
  if (after_read_) after_read_(m_);
  clock_.sample(ref_);
  state_ = &source_.update(m_, ref_.stance, estimator_t);
  const bool usable = source_.usable();
  if (usable) {
    const interface::EstimatedState& est = *state_;
    const Eigen::Matrix3d R = est.orientation.toRotationMatrix();
    clock_.setHubVelocities(controller_.hubVelocities());  // the last tick's
    clock_.pace(est.position, est.linear_velocity, m_.joint_position, m_.joint_velocity, t, period_,
                ref_, std::atan2(R(1, 0), R(0, 0)));
    controller_.tick(m_, est, ref_, t, command_);
  }
  robot_.write(command_);  // after an unusable state: the last command
  return usable;
}

void ClosedLoop::holdTick() {
  robot_.read(m_);
  robot_.write(command_);
}

const Eigen::VectorXd& ClosedLoop::estimatedQ() {
  q_estimated_.head<3>() = state_->position;
  q_estimated_.segment<4>(3) = state_->orientation.coeffs();  // x y z w, the model's layout
  for (const model::Joint& j : model_.joints())
    q_estimated_[j.q_index] = m_.joint_position[j.index];
  return q_estimated_;
}

void ClosedLoop::logCore(LogRow& r, double t, const Eigen::VectorXd& q, bool hold) const {
  const Eigen::Vector3d rpy = baseRollPitchYaw(q), rpy_ref = baseRollPitchYaw(ref_.q);
  r.push(t);
  for (int i = 0; i < 3; ++i) r.push(q[i]);
  for (int i = 0; i < 3; ++i) r.push(rpy[i]);
  for (int i = 0; i < 3; ++i) r.push(ref_.q[i]);
  for (int i = 0; i < 3; ++i) r.push(rpy_ref[i]);
  r.push(ref_.plan_t);
  r.push(ref_.pace);
  r.push(hold ? 0.0 : controller_.timing().total_us);
  r.push(hold ? 0.0 : controller_.timing().wbc_us);
  for (const model::Joint& j : model_.joints()) r.push(q[j.q_index]);
  for (int i = 0; i < model_.nJoints(); ++i) r.push(command_.value[i]);
  for (int l = 0; l < interface::kLegs; ++l) r.push(ref_.stance[l] ? 1.0 : 0.0);
}

}  // namespace walkex::harness
