// The mixer: per joint, the command its actuation mode (machine.yaml) can take. Torque joints get
// a torque, velocity joints a speed, wheels the wheel-speed loop's spin command; every value is
// clamped to the joint's limit. A velocity-only joint never receives a torque: there is no path
// for one.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "walkex/interface/reference.hpp"
#include "walkex/interface/robot_interface.hpp"
#include "walkex/model/model.hpp"

namespace walkex::control {

class Mixer {
 public:
  explicit Mixer(const model::Model& model);
  /// torques, velocities: per joint (only the entries of the matching mode are read);
  /// wheel_speeds: per leg (LF, RF, LH, RH).
  void mix(const Eigen::VectorXd& torques, const Eigen::VectorXd& velocities,
           const std::array<double, interface::kLegs>& wheel_speeds, interface::Command& out) const;
  int wheelJoint(int leg) const { return wheel_joint_[leg]; }
  bool isTorqueJoint(int joint) const { return torque_[joint]; }

 private:
  const model::Model& model_;
  std::vector<bool> torque_;
  std::array<int, interface::kLegs> wheel_joint_{};
};

}  // namespace walkex::control
