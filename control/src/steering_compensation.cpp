#include "walkex/control/steering_compensation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "walkex/common/check.hpp"

namespace walkex::control {

SteeringCompensation::SteeringCompensation(SteeringGains gains) : g_(gains) {
  WALKEX_THROW_UNLESS(
      std::isfinite(g_.gain) && g_.gain >= 0.0 && std::isfinite(g_.integral) && g_.integral >= 0.0,
      "steering compensation gains must be finite and ≥ 0");
  WALKEX_THROW_UNLESS(std::isfinite(g_.max_angle) && g_.max_angle >= 0.0,
                      "steering compensation max angle " + std::to_string(g_.max_angle));
  WALKEX_THROW_UNLESS(std::isfinite(g_.full_speed) && g_.full_speed > 0.0,
                      "steering compensation full speed " + std::to_string(g_.full_speed));
}

double SteeringCompensation::update(const Eigen::Vector3d& base,
                                    const interface::ReferencePoint& ref, double dt) {
  const Eigen::Vector2d v = ref.u.head<2>();
  const double to_own = 1.0 / std::max(ref.pace, 1e-3);
  double speed = v.norm() * to_own;
  for (int l = 0; l < interface::kLegs; ++l)
    speed = std::min(speed, ref.wheel_velocity[l].head<2>().norm() * to_own);
  // Only in a drive: a plan that steps places its wheels itself (ReferencePoint::drive).
  if (!ref.drive || !enabled() || !(speed > 1e-6)) {  // nothing rolls along a planned track
    angle_ = 0.0;
    return angle_;
  }
  const double s = std::min(1.0, speed / g_.full_speed);
  const Eigen::Vector2d left(-v.y(), v.x());
  const double e = left.normalized().dot((ref.q.head<2>() - base.head<2>()));
  integral_ = std::clamp(integral_ + s * g_.integral * e * dt, -g_.max_angle, g_.max_angle);
  angle_ = std::clamp(s * (g_.gain * e + integral_), -g_.max_angle, g_.max_angle);
  return angle_;
}

}  // namespace walkex::control
