#include "walkex/control/reference/reference_clock.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace walkex::control {

ReferenceClock::ReferenceClock(const interface::Reference& reference, PaceConfig config, double t0,
                               const model::Model* model)
    : reference_(reference), c_(config), tau_(t0) {
  if (c_.enabled && c_.limb_lever_m > 0.0) {
    if (!model) throw std::invalid_argument("ReferenceClock: limb_lever_m needs the model");
    const auto& joints = model->joints();
    for (int l = 0; l < interface::kLegs; ++l) {
      const std::string prefix = std::string(interface::kLegNames[l]) + "_";
      for (int j = 0; j < static_cast<int>(joints.size()); ++j)
        if (joints[j].name.rfind(prefix, 0) == 0 &&
            !joints[j].continuous)  // the wheels have no encoder
          limbs_[l].push_back({j, joints[j].q_index, joints[j].u_index, 0.0});
    }
  }
  if (c_.enabled && !(c_.min_pace > 0.0 && c_.min_pace <= 1.0))
    throw std::invalid_argument("ReferenceClock: min_pace must be in (0, 1]");
  if (c_.enabled && !(c_.error_span_m > 0.0))
    throw std::invalid_argument("ReferenceClock: error_span_m must be positive");
  // Below hold_lag_m the bound would hold every lag the stall rule is there to judge by progress.
  if (c_.enabled && c_.hold_lag_max_m < c_.hold_lag_m)
    throw std::invalid_argument(
        "ReferenceClock: hold_lag_max_m (" + std::to_string(c_.hold_lag_max_m) +
        ") must be at least hold_lag_m (" + std::to_string(c_.hold_lag_m) + ")");
}

void ReferenceClock::sample(interface::ReferencePoint& out) const { reference_.sample(tau_, out); }

double ReferenceClock::paceFor(double error) const {
  const double x = std::clamp((error - c_.error_start_m) / c_.error_span_m, 0.0, 1.0);
  return 1.0 - (1.0 - c_.min_pace) * x * x * (3.0 - 2.0 * x);
}

void ReferenceClock::hold(interface::ReferencePoint& ref) const {
  const Eigen::Rotation2Dd turn(hold_turn_);
  const auto move = [&](Eigen::Vector3d& p) {
    p.head<2>() = turn * (p.head<2>() - hold_pivot_) + hold_target_;
  };
  Eigen::Vector3d base = ref.q.head<3>();
  move(base);
  ref.q.head<3>() = base;
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(hold_turn_, Eigen::Vector3d::UnitZ()));
  ref.q.segment<4>(3) = (yaw * model::baseQuaternion(ref.q)).normalized().coeffs();
  for (Eigen::Vector3d& w : ref.wheel_position) move(w);
  move(ref.shovel_position);
  ref.shovel_orientation = yaw * ref.shovel_orientation;
  ref.u.setZero();
  for (Eigen::Vector3d& w : ref.wheel_velocity) w.setZero();
  ref.shovel_twist.setZero();
}

void ReferenceClock::pace(const Eigen::Vector3d& base_position,
                          const Eigen::Vector3d& base_velocity,
                          const Eigen::VectorXd& joint_position,
                          const Eigen::VectorXd& joint_velocity, double now, double dt,
                          interface::ReferencePoint& ref, double base_yaw) {
  if (holding_) {
    hold(ref);
    pace_ = 0.0;
    ref.plan_t = tau_;
    ref.t = now;
    ref.pace = 0.0;
    return;
  }
  double s = 1.0;
  if (c_.enabled) {
    // How far the base is behind the plan along the plan's own direction of motion.
    const Eigen::Vector2d v = ref.u.head<2>(), e = ref.q.head<2>() - base_position.head<2>();
    const double scale = std::max(v.norm(), c_.direction_speed_mps);
    double behind = e.dot(v) / scale;
    // Across it, beyond across_from_m: a base that drifts sideways off a shift needs time to be
    // steered back, and a plan that runs on leaves it there (docs/plan-decisions.md).
    const double across = std::abs(e.x() * v.y() - e.y() * v.x()) / scale;
    const double along = behind;
    behind += std::max(0.0, across - c_.across_from_m);
    // A stall is a lag that no longer shrinks: a machine far behind that still creeps along (a
    // drive in deep clay at 0.1 m/s) is not held, for it gets there. Its progress is the slowest
    // of the base and its stance hubs along the plan (a base that creeps on over wheels stopped
    // at a step only swings its legs back), low-passed as the limbs' rates are, so that one
    // noisy tick neither holds nor releases it.
    double slowest = base_velocity.head<2>().dot(v) / scale;
    if (hubs_known_)
      for (int l = 0; l < interface::kLegs; ++l)
        if (ref.stance[l]) slowest = std::fmin(slowest, hub_velocity_[l].head<2>().dot(v) / scale);
    const double a = dt / (dt + kProgressFilterS);
    if (std::isfinite(slowest)) progress_ += a * (slowest - progress_);  // a NaN tick is skipped
    const bool stuck =
        along > c_.hold_lag_m && (progress_ < c_.stall_speed_mps || along > c_.hold_lag_max_m);
    off_plan_s_ = (stuck || across > c_.hold_across_m) ? off_plan_s_ + dt : 0.0;
    if (off_plan_s_ > c_.hold_after_s) {
      const Eigen::Matrix3d R = model::baseQuaternion(ref.q).toRotationMatrix();
      hold_turn_ = std::isfinite(base_yaw)
                       ? std::remainder(base_yaw - std::atan2(R(1, 0), R(0, 0)), 2.0 * M_PI)
                       : 0.0;
      hold_pivot_ = ref.q.head<2>();
      hold_target_ = base_position.head<2>();
      holding_ = true;
      hold_start_ = now;
      pace(base_position, base_velocity, joint_position, joint_velocity, now, dt, ref, base_yaw);
      return;
    }
    // Waiting helps a base that moves but not fast enough (soft soil); a base that does not move
    // along the plan at all is held by something else, and a waiting plan would wait forever.
    double progress = base_velocity.head<2>().dot(v) / scale;
    for (int l = 0; l < interface::kLegs; ++l) {
      for (LimbJoint& j : limbs_[l]) {
        const double q = joint_position[j.joint];
        if (std::isfinite(joint_velocity[j.joint]))
          j.rate += a * (joint_velocity[j.joint] - j.rate);
        const double qd = j.rate;
        if (ref.stance[l] || !std::isfinite(q)) continue;
        const double u_ref = ref.u[j.u_index];
        const double to_m =
            c_.limb_lever_m / std::max(std::abs(u_ref), c_.direction_speed_mps / c_.limb_lever_m);
        const double lag = (ref.q[j.q_index] - q) * u_ref * to_m;
        if (lag > behind) behind = lag, progress = qd * u_ref * to_m;
      }
    }
    // Waiting for limbs, a new contact phase is a new limb to wait for: what held the last one
    // need not hold this one.
    if (c_.limb_lever_m > 0.0 && ref.stance != last_stance_) gave_up_ = false, stalled_s_ = 0.0;
    last_stance_ = ref.stance;
    stalled_s_ = (pace_ < 1.0 && progress < c_.stall_speed_mps) ? stalled_s_ + dt : 0.0;
    if (stalled_s_ > c_.patience_s) gave_up_ = true;
    if (behind < c_.error_start_m) gave_up_ = false;
    // A drive's wheels roll at the pace, and in soft soil the slip that gives them traction goes
    // with it: a drive never waits below drive_min_pace (controller.yaml: 1, not at all).
    const double target =
        gave_up_ ? 1.0 : std::max(paceFor(behind), ref.drive ? c_.drive_min_pace : 0.0);
    const double step = c_.pace_rate * dt;  // a jump in the pace would jump every rate reference
    s = std::clamp(target, pace_ - step, pace_ + step);
  }
  pace_ = s;
  if (s != 1.0) {
    ref.u *= s;
    for (auto& w : ref.wheel_velocity) w *= s;
    ref.shovel_twist *= s;
  }
  ref.plan_t = tau_;
  ref.t = now;
  ref.pace = s;
  tau_ += s * dt;
}

}  // namespace walkex::control
