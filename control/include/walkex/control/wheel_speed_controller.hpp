// Wheel speed control without wheel encoders (the paper's eq. 16–17): the planned rolling speed
// fed forward plus PI on the wheel's position error along its rolling direction,
//   ω = (e_x·v_ref)/r + (kp e_w + ki ∫e_w)/r,   e_w = e_x·(p_ref − p),
// where p is the contact point from the estimated base pose and the leg encoders. Nothing reads a
// measured wheel speed. The integral is clamped (anti-windup) and frozen while the command
// saturates, while the wheel is in swing, and while the command would run the rim more than
// slip_freeze ahead of the wheel's ground speed in the direction the integral grows: a slipping
// wheel gains no traction from more spin (docs/wbc.md).
//
// The drive valves pass no flow below a dead band of their command (a commissioning test finds
// it, as it finds the cylinders' seal friction): while the plan rolls the wheel the command is
// pushed past it, ω_out = ω + s·b·ω_max·tanh(ω / w), s = min(1, |ω_plan| / w), the tanh fading
// the push near a zero command so that it does not chatter between ±b·ω_max, and s keeping a
// wheel the plan holds still out of it (pushed, the PI's small corrections rocked a standing
// machine). Without it every wheel speed below b·ω_max (0.22 m/s
// at the rim with HEAP's 8 %) waits for the integral: the base lagged 6–9 cm behind the plans.
#pragma once

#include <array>
#include <limits>

#include <Eigen/Core>

#include "walkex/interface/reference.hpp"

namespace walkex::control {

struct WheelSpeedGains {
  double kp = 1.0, ki = 0.2, integral_limit = 0.5;
  double radius = 0.0;            ///< m: the model's wheelRadius()
  double speed_limit = 4.45;      ///< rad/s
  double dead_band = 0.0;         ///< the valves' dead band, fraction of the full command
  double dead_band_width = 0.05;  ///< rad/s: below this command the dead-band push fades out
  double slip_freeze =
      0.0;  ///< m/s: no integration while the rim would outrun the ground by more (0: off)
  /// m/s: while the machine slides sideways (`sliding` in update), a stance rim never runs
  /// further ahead of (or behind) its ground speed than this plus slip_limit_ratio of the
  /// reference rim speed: traction control (infinite: off).
  double slip_limit = std::numeric_limits<double>::infinity();
  double slip_limit_ratio = 0.0;
};

/// Whether the ground slips across a wheel rolling along `e_x` (in I) faster than `threshold`
/// (m/s): the horizontal slip's component across the wheel. Along the wheel the estimator's slip
/// is hardly observed (its wheel rows are lateral) and says nothing. False for a NaN slip or a
/// wheel whose rolling direction is vertical.
bool slidesAcross(const Eigen::Vector3d& e_x, const Eigen::Vector2d& ground_slip, double threshold);

class WheelSpeedController {
 public:
  /// Throws PreconditionError for a radius that is not positive and finite (the gains' radius
  /// has no default: it is the model's).
  explicit WheelSpeedController(WheelSpeedGains gains);
  /// One tick: per leg the contact point and its rolling direction, the reference; dt in s.
  /// Returns the wheel spin command of `leg` in rad/s (about the axle, +: rolls along +e_x).
  /// `pace`: the reference clock's (ReferencePoint::pace; ref_velocity is scaled by it). Whether
  /// the plan rolls the wheel is judged at the plan's own speed, ref_velocity / pace: a plan
  /// played slower still rolls its wheels, and they still need the push past the band.
  /// `ground_speed`: the contact frame's speed along e_x (m/s; NaN: unknown, no slip freeze).
  /// `sliding`: the machine slides sideways over the ground (the slip limit applies).
  double update(int leg, const Eigen::Vector3d& point, const Eigen::Vector3d& e_x,
                const Eigen::Vector3d& ref_point, const Eigen::Vector3d& ref_velocity, bool stance,
                double dt, double pace = 1.0,
                double ground_speed = std::numeric_limits<double>::quiet_NaN(),
                bool sliding = false);
  double positionError(int leg) const { return error_[leg]; }
  double integral(int leg) const { return integral_[leg]; }
  void reset();

 private:
  double pastDeadBand(double command, double planned) const;

  WheelSpeedGains g_;
  std::array<double, interface::kLegs> integral_{}, error_{};
};

}  // namespace walkex::control
