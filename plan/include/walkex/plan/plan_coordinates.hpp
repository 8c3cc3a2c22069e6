// The planner's coordinates x = [r_IB (3); roll, pitch, yaw (3); q_j] (plan_kinematics.hpp): the
// base's entries by name, the joints at their velocity index (model::Joint::u_index).
#pragma once

namespace walkex::plan {

struct PlanCoordinates {
  static constexpr int kBaseX = 0, kBaseY = 1, kBaseZ = 2;
  static constexpr int kRoll = 3, kPitch = 4, kYaw = 5;
  static constexpr int kBase = 6;  ///< the base's entries; the joints follow
};

}  // namespace walkex::plan
