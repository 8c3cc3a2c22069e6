#include "walkex/control/mixer.hpp"

#include <algorithm>
#include <string>

namespace walkex::control {

Mixer::Mixer(const model::Model& model) : model_(model) {
  for (const model::Joint& j : model.joints())
    torque_.push_back(j.mode == model::ActuationMode::kTorque);
  for (int l = 0; l < interface::kLegs; ++l) {
    wheel_joint_[l] = model.jointId(std::string(interface::kLegNames[l]) + "_WHEEL");
    if (torque_[wheel_joint_[l]])
      throw std::invalid_argument("Mixer: wheel joints must be velocity-controlled (machine.yaml)");
  }
}

void Mixer::mix(const Eigen::VectorXd& torques, const Eigen::VectorXd& velocities,
                const std::array<double, interface::kLegs>& wheel_speeds,
                interface::Command& out) const {
  for (const model::Joint& j : model_.joints()) {
    const int i = j.index;
    const double limit = torque_[i] ? j.limits.effort : j.limits.velocity;
    const double value = torque_[i] ? torques[i] : velocities[i];
    out.value[i] = std::clamp(std::isfinite(value) ? value : 0.0, -limit, limit);
  }
  for (int l = 0; l < interface::kLegs; ++l) {
    const model::Joint& j = model_.joint(wheel_joint_[l]);
    out.value[wheel_joint_[l]] = std::clamp(wheel_speeds[l], -j.limits.velocity, j.limits.velocity);
  }
}

}  // namespace walkex::control
