// The machine the twin simulates: the nominal description with a scenario's `twin:` variation
// applied (twin_variation.hpp), or another description checked to have the same joints. What the
// controller assumes stays the nominal Model; this is only ever handed to the TwinInterface and
// the standing start's settling.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "walkex/model/machine_config.hpp"
#include "walkex/model/model.hpp"
#include "walkex/model/sensor_config.hpp"
#include "walkex/twin/twin_interface.hpp"
#include "walkex/twin/twin_variation.hpp"

namespace walkex::twin {

struct TwinMachine {
  model::MachineConfig machine;
  model::Model model;
  model::SensorConfig sensors;               ///< sensors.yaml with the noise and bias scales
  std::vector<ActuatorVariation> actuators;  ///< per joint; empty where none was asked for
};

/// The nominal machine (its model, machine.yaml and sensors.yaml) with `variation` applied.
/// `source` is the scenario file: ConfigError "<source>:<line>: twin.<field>: …" for a body, joint
/// or group that is not the machine's, a frame named instead of its body, a description whose
/// joints differ, or a variation that leaves a parameter's range.
TwinMachine buildTwinMachine(const model::Model& nominal, const model::MachineConfig& machine,
                             const model::SensorConfig& sensors, const TwinVariation& variation,
                             const std::string& source);

/// The machine's total mass and CoM at its nominal posture, in the base frame (run.json's
/// `twin` entry compares the twin's with the nominal's).
struct MassSummary {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
};
MassSummary massSummary(const model::Model& model);

}  // namespace walkex::twin
