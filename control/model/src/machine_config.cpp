#include "walkex/model/machine_config.hpp"

#include <limits>

#include "walkex/common/config/yaml_reader.hpp"

namespace walkex::model {

const char* toString(ActuationMode mode) {
  return mode == ActuationMode::kTorque ? "torque" : "velocity";
}

JointLimits LimitsSpec::limits() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {lower.value_or(-kInf), upper.value_or(kInf), velocity, effort};
}

void LimitsSpec::validate(const config::Validation& v) const {
  v.require(lower.has_value() == upper.has_value(), "",
            "expected both 'lower' and 'upper' (or neither, for a continuous joint)");
  v.require(!lower || *lower <= *upper, "", "expected lower <= upper");
}

const JointActuation* MachineConfig::find(const std::string& joint) const {
  for (const auto& [name, j] : joints)
    if (name == joint) return &j;
  return nullptr;
}

void MachineConfig::validate(const config::Validation& v) const {
  for (const auto& [name, value] : nominal_posture)
    v.require(find(name) != nullptr, "nominal_posture." + name,
              "expected a joint listed under 'joints'");
}

MachineConfig parseMachineConfig(const std::string& yaml_text, const std::string& source) {
  MachineConfig cfg = config::parseConfig<MachineConfig>(yaml_text, source);
  cfg.source = source;
  for (auto& [name, j] : cfg.joints) j.name = name;
  return cfg;
}

MachineConfig loadMachineConfig(const std::string& path) {
  return parseMachineConfig(config::readFileText(path), path);
}

}  // namespace walkex::model
