// Wheel speed control without wheel encoders (the paper's eq. 16–17): the planned rolling speed
// fed forward plus PI on the wheel's position error along its rolling direction,
//   ω = (e_x·v_ref)/r + (kp e_w + ki ∫e_w)/r,   e_w = e_x·(p_ref − p),
// where p is the contact point from the estimated base pose and the leg encoders. Nothing reads a
// measured wheel speed. The integral is clamped (anti-windup) and frozen while the command
// saturates or the wheel is in swing.
#pragma once

#include <array>

#include <Eigen/Core>

#include "walkex/interface/reference.hpp"

namespace walkex::control {

struct WheelSpeedGains {
  double kp = 1.0, ki = 0.2, integral_limit = 0.5;
  double radius = 0.6296;
  double speed_limit = 4.45;  ///< rad/s
};

class WheelSpeedController {
 public:
  explicit WheelSpeedController(WheelSpeedGains gains) : g_(gains) {}
  /// One tick: per leg the contact point and its rolling direction, the reference; dt in s.
  /// Returns the wheel spin command of `leg` in rad/s (about the axle, +: rolls along +e_x).
  double update(int leg, const Eigen::Vector3d& point, const Eigen::Vector3d& e_x, const Eigen::Vector3d& ref_point,
                const Eigen::Vector3d& ref_velocity, bool stance, double dt);
  double positionError(int leg) const { return error_[leg]; }
  double integral(int leg) const { return integral_[leg]; }
  void reset();

 private:
  WheelSpeedGains g_;
  std::array<double, interface::kLegs> integral_{}, error_{};
};

}  // namespace walkex::control
