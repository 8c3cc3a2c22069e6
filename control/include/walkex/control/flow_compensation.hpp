// The leg and arm cylinders' valves need a pressure drop for their flow: pushing at the joint
// speed v, a valve holds only 1 − (v / v_max)² of the pressure asked for, and nothing at the
// flow-limited speed v_max (Q ∝ √(p_s − p_L)). A torque along the wanted motion is divided by that
// factor, by at most `max_gain` (the factor vanishes at v_max); a torque against the motion
// (braking, the valve metering out) is left as it is.
//
// Without it a swinging leg asked for 0.43 rad/s by a plan moved at 0.27–0.33 rad/s and landed
// 0.1 rad short (docs/wbc.md).
#pragma once

#include <algorithm>

namespace walkex::control {

/// `velocity`: the wanted joint speed (the plan's); `flow_limited_speed` > 0.
inline double flowCompensated(double torque, double velocity, double flow_limited_speed,
                              double max_gain) {
  if (max_gain <= 1.0 || torque * velocity <= 0.0) return torque;
  const double s = velocity / flow_limited_speed;
  return torque / std::max(1.0 - s * s, 1.0 / max_gain);
}

}  // namespace walkex::control
