#include "walkex/control/wheel_speed_controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "walkex/common/check.hpp"

namespace walkex::control {

bool slidesAcross(const Eigen::Vector3d& e_x, const Eigen::Vector2d& ground_slip,
                  double threshold) {
  const Eigen::Vector2d along = e_x.head<2>();
  if (!ground_slip.allFinite() || !(along.norm() > 1e-6)) return false;
  return std::abs(along.x() * ground_slip.y() - along.y() * ground_slip.x()) / along.norm() >
         threshold;
}

WheelSpeedController::WheelSpeedController(WheelSpeedGains gains) : g_(gains) {
  WALKEX_THROW_UNLESS(
      std::isfinite(g_.radius) && g_.radius > 0.0,
      "the wheel radius is " + std::to_string(g_.radius) + " m (the model's wheelRadius())");
}

double WheelSpeedController::update(int leg, const Eigen::Vector3d& point,
                                    const Eigen::Vector3d& e_x, const Eigen::Vector3d& ref_point,
                                    const Eigen::Vector3d& ref_velocity, bool stance, double dt,
                                    double pace, double ground_speed, bool sliding) {
  const double feed_forward = e_x.dot(ref_velocity) / g_.radius;
  const double planned = feed_forward / std::max(pace, 1e-3);
  if (!stance) {  // a lifted wheel just spins at the planned speed
    error_[leg] = 0.0;
    return pastDeadBand(std::clamp(feed_forward, -g_.speed_limit, g_.speed_limit), planned);
  }
  const double e = e_x.dot(ref_point - point);
  error_[leg] = e;
  const double unclamped =
      feed_forward + (g_.kp * e + g_.ki * (integral_[leg] + e * dt)) / g_.radius;
  double command = std::clamp(unclamped, -g_.speed_limit, g_.speed_limit);
  // Traction control while sliding: the soil's shear is near its limit within a little slip; more
  // spin buys no traction and turns the shear along the rim, away from the side load that the
  // slide says the wheels cannot hold. Not sliding, the spin is left alone: in mud a crab drive
  // needs it (x-y RMS 4.8 → 5.9 cm limited throughout).
  if (sliding && std::isfinite(g_.slip_limit) && std::isfinite(ground_speed)) {
    const double band = g_.slip_limit + g_.slip_limit_ratio * std::abs(feed_forward) * g_.radius;
    command =
        std::clamp(command, (ground_speed - band) / g_.radius, (ground_speed + band) / g_.radius);
  }
  // A rim already outrunning the ground in the integral's direction is slipping: more spin
  // buys no traction (the soil's shear is at its limit) and spends the lateral grip.
  const double outrun = command * g_.radius - ground_speed;
  const bool slipping = g_.slip_freeze > 0.0 && std::isfinite(ground_speed) &&
                        std::abs(outrun) > g_.slip_freeze && outrun * e > 0.0;
  if (command == unclamped && !slipping)  // integrate only while the drive can act on it
    integral_[leg] = std::clamp(integral_[leg] + e * dt, -g_.integral_limit, g_.integral_limit);
  return pastDeadBand(command, planned);
}

double WheelSpeedController::pastDeadBand(double command, double planned) const {
  if (g_.dead_band <= 0.0) return command;
  // Only while the plan rolls the wheel: standing, the PI's small corrections stay inside the band
  // (pushed, they made a standing machine creep and rock).
  const double rolling = std::min(1.0, std::abs(planned) / g_.dead_band_width);
  const double push =
      rolling * g_.dead_band * g_.speed_limit * std::tanh(command / g_.dead_band_width);
  return std::clamp(command + push, -g_.speed_limit, g_.speed_limit);
}

void WheelSpeedController::reset() {
  integral_.fill(0.0);
  error_.fill(0.0);
}

}  // namespace walkex::control
