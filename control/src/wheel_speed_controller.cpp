#include "walkex/control/wheel_speed_controller.hpp"

#include <algorithm>

namespace walkex::control {

double WheelSpeedController::update(int leg, const Eigen::Vector3d& point, const Eigen::Vector3d& e_x,
                                    const Eigen::Vector3d& ref_point, const Eigen::Vector3d& ref_velocity, bool stance,
                                    double dt) {
  const double feed_forward = e_x.dot(ref_velocity) / g_.radius;
  if (!stance) {  // a lifted wheel just spins at the planned speed
    error_[leg] = 0.0;
    return std::clamp(feed_forward, -g_.speed_limit, g_.speed_limit);
  }
  const double e = e_x.dot(ref_point - point);
  error_[leg] = e;
  const double unclamped = feed_forward + (g_.kp * e + g_.ki * (integral_[leg] + e * dt)) / g_.radius;
  const double command = std::clamp(unclamped, -g_.speed_limit, g_.speed_limit);
  if (command == unclamped)  // integrate only while the drive can act on it
    integral_[leg] = std::clamp(integral_[leg] + e * dt, -g_.integral_limit, g_.integral_limit);
  return command;
}

void WheelSpeedController::reset() {
  integral_.fill(0.0);
  error_.fill(0.0);
}

}  // namespace walkex::control
