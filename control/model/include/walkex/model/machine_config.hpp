// machine.yaml: what the URDF cannot say about the machine. Per joint the actuation mode, whether
// it has an encoder, its limits (the single source; the URDF must agree) and the hydraulic
// parameters the twin uses; and the nominal posture. Each struct mirrors one map of the file
// (field = key, common/config/field.hpp).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "walkex/common/config/field.hpp"

namespace walkex::model {

enum class ActuationMode { kTorque, kVelocity };

const char* toString(ActuationMode mode);

struct JointLimits {
  double lower = 0.0;     ///< rad or m; -inf for continuous joints
  double upper = 0.0;     ///< rad or m; +inf for continuous joints
  double velocity = 0.0;  ///< rad/s or m/s
  double effort = 0.0;    ///< N·m or N
};

/// A joint's `limits` map: lower and upper both or neither (a continuous joint).
struct LimitsSpec {
  std::optional<double> lower, upper;
  double velocity = 0.0, effort = 0.0;
  bool hasPosition() const { return lower.has_value(); }
  JointLimits limits() const;  ///< ±inf where continuous
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(lower).optional().units("rad or m").doc("none: a continuous joint"));
    a(WALKEX_FIELD(upper).optional().units("rad or m"));
    a(WALKEX_FIELD(velocity).above(0.0).units("rad/s or m/s"));
    a(WALKEX_FIELD(effort).above(0.0).units("N·m or N"));
  }
  void validate(const config::Validation& v) const;
};

/// A joint's hydraulic model (the twin's actuators; twin/hydraulic_actuators.hpp says which a
/// torque or a velocity joint needs). Shared sets are YAML anchors under hydraulics_presets.
struct HydraulicParameters {
  // Both kinds.
  std::optional<double> dead_time_s;
  // Torque joints: pressure-feedback valves, seal friction (LuGre).
  std::optional<double> pressure_time_constant_s, coulomb_friction, viscous_friction,
      static_friction, stribeck_velocity, presliding_displacement, flow_limited_speed;
  // Velocity joints: proportional valves and motors.
  std::optional<double> lag_time_constant_s, dead_band, flow_exponent, gain_error, load_droop;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(dead_time_s).in(0.0, 1.0).optional().doc("valve and hoses"));
    a(WALKEX_FIELD(pressure_time_constant_s)
          .in(1e-4, 10.0)
          .optional()
          .doc("torque: the pressure loop's lag"));
    a(WALKEX_FIELD(coulomb_friction).in(0.0, 1e9).optional().units("N·m or N").doc("torque"));
    a(WALKEX_FIELD(viscous_friction)
          .in(0.0, 1e9)
          .optional()
          .units("N·m·s/rad or N·s/m")
          .doc("torque"));
    a(WALKEX_FIELD(static_friction)
          .in(0.0, 1e9)
          .optional()
          .units("N·m or N")
          .doc("torque: breakaway, ≥ coulomb_friction"));
    a(WALKEX_FIELD(stribeck_velocity)
          .in(1e-6, 10.0)
          .optional()
          .units("rad/s or m/s")
          .doc("torque"));
    a(WALKEX_FIELD(presliding_displacement)
          .in(1e-7, 0.1)
          .optional()
          .units("rad or m")
          .doc("torque: seal travel before breakaway"));
    a(WALKEX_FIELD(flow_limited_speed)
          .in(1e-6, 100.0)
          .optional()
          .units("rad/s or m/s")
          .doc("torque: the pump's flow share at full stroke"));
    a(WALKEX_FIELD(lag_time_constant_s).in(1e-4, 10.0).optional().doc("velocity: spool + motor"));
    a(WALKEX_FIELD(dead_band).in(0.0, 0.9).optional().doc("velocity: fraction of full command"));
    a(WALKEX_FIELD(flow_exponent).in(0.2, 5.0).optional().doc("velocity: flow ∝ current^this"));
    a(WALKEX_FIELD(gain_error).in(-0.9, 0.9).optional().doc("velocity: true full-scale flow off"));
    a(WALKEX_FIELD(load_droop).in(0.0, 0.9).optional().doc("velocity: speed lost at full effort"));
  }
  void validate(const config::Validation& v) const {
    v.require(!static_friction || !coulomb_friction || *static_friction >= *coulomb_friction,
              "static_friction", "expected at least coulomb_friction (breakaway above Coulomb)");
  }
};

struct JointActuation {
  std::string name;  ///< its key under `joints`
  ActuationMode mode = ActuationMode::kTorque;
  bool encoder = true;
  LimitsSpec limits;
  HydraulicParameters hydraulics;
  int line = 0;  ///< line of the joint's entry in the file, for error messages
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(mode).doc("what the joint's valve takes"));
    a(WALKEX_FIELD(encoder).doc("the joint has a position sensor"));
    a(WALKEX_FIELD(limits).doc("the single source of the joint limits (the URDF must agree)"));
    a(WALKEX_FIELD(hydraulics).optional().doc("the twin's actuator model"));
  }
};

/// Parsed machine.yaml. Copyable value.
struct MachineConfig {
  std::string source;  ///< file path or a name given by the caller
  std::map<std::string, HydraulicParameters> hydraulics_presets;  ///< anchors for `hydraulics`
  std::vector<std::pair<std::string, JointActuation>> joints;     ///< in file order
  std::map<std::string, double> nominal_posture;                  ///< joint → nominal position

  const JointActuation* find(const std::string& joint) const;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(hydraulics_presets).optional().doc("shared sets, referenced as YAML anchors"));
    a(WALKEX_FIELD(joints).doc("joint name → its actuation"));
    a(WALKEX_FIELD(nominal_posture).optional().units("rad or m").doc("joint → nominal position"));
  }
  void validate(const config::Validation& v) const;
};

/// Parses machine.yaml text. `source` names it in error messages. Throws ConfigError.
MachineConfig parseMachineConfig(const std::string& yaml_text, const std::string& source);
/// Reads and parses a machine.yaml file. Throws ConfigError.
MachineConfig loadMachineConfig(const std::string& path);

}  // namespace walkex::model

namespace walkex::config {

template <>
struct EnumWords<model::ActuationMode> {
  static constexpr std::pair<model::ActuationMode, const char*> kWords[] = {
      {model::ActuationMode::kTorque, "torque"}, {model::ActuationMode::kVelocity, "velocity"}};
};

}  // namespace walkex::config
