// Lateral-slip compensation: the stance wheels crab-steered towards the planned base track. A
// rolling wheel that carries a side force (a slope's downhill pull, a turn's) creeps sideways at
// a slip angle: the soil's shear grows with lateral displacement and relaxes as the patch rolls on
// (wheel_soil_contact.hpp), so steady rolling under a side load drifts at an angle off the
// heading. The planned headings know nothing of it, and the stance legs' stiff STEER impedance
// holds them: on a 10° side slope the machine drifted 0.3 m downhill over 12 m with its heading
// exactly on the plan.
//
// With e the base's distance left of the planned direction of travel to its planned position,
// and s = min(1, v / full_speed) fading it out towards standstill, v the slower of the planned
// base speed and the slowest stance wheel's planned ground speed (a standing wheel holds side
// load by shear without creeping, and anchors the machine: a base shifted over standing wheels,
// as a step's shifts are, is the legs' to correct), every stance wheel's heading is turned by
//   δ = clamp(s·(k_e·e + I), ±δ_max),   İ = s·k_i·e (I clamped to ±δ_max),
// positive to the left of travel, forward or reverse alike. The integral finds the slip angle; the
// proportional part closes the error with the time constant 1/(v·k_e). One angle for every wheel
// (a crab), not one per wheel: per-wheel corrections that each chase their own patch's error
// steered the lightly loaded uphill wheels to the limit against the others, and a machine whose
// wheels disagree on its direction scrubs instead of moving. The base's yaw stays the yaw
// task's. Only in a drive (ReferencePoint::drive): a plan that steps places its wheels itself, and
// compensating in its four-wheel shifts cost the mud step turn 3 cm of base x-y RMS (0.043 →
// 0.073 m at seed 1).
#pragma once

#include <Eigen/Core>

#include "walkex/interface/reference.hpp"

namespace walkex::control {

struct SteeringGains {
  double gain = 0.0;        ///< k_e, rad/m (0 with integral 0: off)
  double integral = 0.0;    ///< k_i, rad/(m·s)
  double max_angle = 0.17;  ///< δ_max, rad
  double full_speed = 0.2;  ///< m/s of planned base speed from which the full correction applies
};

class SteeringCompensation {
 public:
  explicit SteeringCompensation(SteeringGains gains = {});
  /// One tick: the base's position and the reference point `ref` (its base and stance wheels'
  /// planned velocities are scaled by its pace: the fade is judged at the plan's own speed), in
  /// I; dt in s. Returns the heading correction δ, rad.
  double update(const Eigen::Vector3d& base, const interface::ReferencePoint& ref, double dt);
  double angle() const { return angle_; }
  double integral() const { return integral_; }
  bool enabled() const { return g_.gain > 0.0 || g_.integral > 0.0; }

 private:
  SteeringGains g_;
  double angle_ = 0.0, integral_ = 0.0;
};

}  // namespace walkex::control
