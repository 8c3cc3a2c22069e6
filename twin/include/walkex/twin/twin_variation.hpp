// The twin's machine when it is not the controller's: a scenario's `twin:` block. The controller,
// estimator and planner keep the nominal description (assets/heap); the twin builds its own from
// it with these perturbations, or from another description with the same joints. A model that
// passes only on its own twin proves little about the machine (docs/twin.md, "Model mismatch").
//
// Light header (field.hpp, Eigen): the scenario's struct includes it.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/common/config/field.hpp"
#include "walkex/twin/hydraulic_actuators.hpp"

namespace walkex::twin {

/// One body's build differs: mass, centre of mass, inertia.
struct LinkVariation {
  double mass_scale = 1.0;
  Eigen::Vector3d com_offset_m = Eigen::Vector3d::Zero();  ///< in the body frame
  std::optional<double> inertia_scale;                     ///< absent: mass_scale
  int line = 0;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(mass_scale).above(0.0, 10.0).optional().doc("the body's mass × this"));
    a(WALKEX_FIELD(com_offset_m).in(-5.0, 5.0).optional().doc("added to its CoM, body frame"));
    a(WALKEX_FIELD(inertia_scale)
          .above(0.0, 10.0)
          .optional()
          .doc("its inertia about the CoM × this (absent: mass_scale, the same shape heavier)"));
  }
};

/// Material in the shovel: a point mass in the frame SHOVEL.
struct Payload {
  double mass_kg = 0.0;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< from the SHOVEL frame, in it
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(mass_kg).in(0.0, 1e4).doc("a point mass"));
    a(WALKEX_FIELD(offset_m).in(-3.0, 3.0).optional().doc("from the SHOVEL frame, in it"));
  }
};

/// The twin's sensors noisier or more biased than sensors.yaml says (the estimator keeps
/// sensors.yaml's figures).
struct SensorVariation {
  double noise_scale = 1.0;  ///< encoders, efforts, IMUs, GNSS: each σ × this
  double bias_scale = 1.0;   ///< the IMUs' turn-on bias σ × this
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(noise_scale).in(0.0, 100.0).optional().doc("every noise σ × this"));
    a(WALKEX_FIELD(bias_scale).in(0.0, 100.0).optional().doc("the IMUs' bias σ × this"));
  }
};

struct TwinVariation {
  /// Another description ("" → the nominal one), relative to the scenario file; checked to have
  /// the nominal machine's joints.
  std::string urdf, machine;
  std::string urdf_path, machine_path;         ///< resolved against the scenario's folder
  std::map<std::string, LinkVariation> links;  ///< body (URDF link) name → its variation
  Payload payload;
  /// joint, leg (LF…), `legs`, `wheels`, `arm` (TURN and the arm) or `all` → its actuators'
  /// variation; in file order, a later entry replaces an earlier one on the joints they share.
  std::vector<std::pair<std::string, ActuatorVariation>> actuators;
  /// `all` and/or a wheel (LF, RF, LH, RH) → m added to the rolling radius (a wheel's own entry
  /// adds to `all`'s).
  std::map<std::string, double> wheel_radius_error_m;
  SensorVariation sensors;
  int line = 0;

  /// Whether anything differs from the nominal machine.
  bool empty() const {
    return urdf.empty() && machine.empty() && links.empty() && payload.mass_kg == 0.0 &&
           actuators.empty() && wheel_radius_error_m.empty() && sensors.noise_scale == 1.0 &&
           sensors.bias_scale == 1.0;
  }

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(urdf).optional().doc("another URDF, relative to this file (same joints)"));
    a(WALKEX_FIELD(machine).optional().doc("another machine.yaml, relative to this file"));
    a(WALKEX_FIELD(links).optional().doc("body (URDF link) → mass_scale, com_offset_m, …"));
    a(WALKEX_FIELD(payload).optional().doc("kg in the shovel"));
    a(WALKEX_FIELD(actuators).optional().doc(
        "joint, leg, legs, wheels, arm or all → dead_time_scale, gain_error, …"));
    a(WALKEX_FIELD(wheel_radius_error_m)
          .in(-0.2, 0.2)
          .optional()
          .oneOf(kWheelKeys)
          .doc("all or a wheel → added to its radius"));
    a(WALKEX_FIELD(sensors).optional().doc("noise_scale, bias_scale"));
  }
  static constexpr const char* kWheelKeys[] = {"all", "LF", "RF", "LH", "RH"};
};

}  // namespace walkex::twin
