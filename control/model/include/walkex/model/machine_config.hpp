// machine.yaml: what the URDF cannot say about the machine. Per joint the actuation mode, whether
// it has an encoder, its limits (the single source; the URDF must agree) and the hydraulic
// parameters the twin uses; and the nominal posture.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace walkex::model {

enum class ActuationMode { kTorque, kVelocity };

const char* toString(ActuationMode mode);

struct JointLimits {
  double lower = 0.0;     ///< rad or m; -inf for continuous joints
  double upper = 0.0;     ///< rad or m; +inf for continuous joints
  double velocity = 0.0;  ///< rad/s or m/s
  double effort = 0.0;    ///< N·m or N
};

struct JointActuation {
  std::string name;
  ActuationMode mode = ActuationMode::kTorque;
  bool has_encoder = true;
  bool has_position_limits = true;
  JointLimits limits;
  /// Hydraulic model parameters by name (dead_time_s, pressure_time_constant_s, …); their
  /// meaning belongs to the twin's actuator models.
  std::map<std::string, double> hydraulics;
  int line = 0;  ///< line of the joint's entry in the file, for error messages
};

/// Parsed machine.yaml. Copyable value.
struct MachineConfig {
  std::string source;                     ///< file path or a name given by the caller
  std::vector<JointActuation> joints;     ///< in file order
  std::map<std::string, double> nominal;  ///< joint name → nominal position
  int nominal_line = 0;

  const JointActuation* find(const std::string& joint) const;
};

/// Parses machine.yaml text. `source` names it in error messages. Throws ModelError.
MachineConfig parseMachineConfig(const std::string& yaml_text, const std::string& source);
/// Reads and parses a machine.yaml file. Throws ModelError.
MachineConfig loadMachineConfig(const std::string& path);

}  // namespace walkex::model
