// Building a Model from the URDF and machine.yaml.
//
// Checks made here, each failing with a ModelError that names file, line, element and what was
// expected: well-formed XML; a single tree with a root link; positive masses and positive-
// definite inertias; supported joint types; mimic masters that exist and are not mimics;
// every independent joint present in machine.yaml and every machine.yaml joint in the URDF;
// URDF limits equal to machine.yaml's.
#pragma once

#include <string>

#include "walkex/model/machine_config.hpp"
#include "walkex/model/model.hpp"

namespace walkex::model {

/// Loads the URDF at urdf_path and machine.yaml at machine_path.
Model loadModel(const std::string& urdf_path, const std::string& machine_path);
/// The same with machine.yaml already parsed (callers that need the MachineConfig too).
Model loadModel(const std::string& urdf_path, const MachineConfig& machine);

/// Builds from URDF text. Without a MachineConfig every joint is torque-controlled with an
/// encoder and the URDF's limits (for test fixtures such as a double pendulum).
Model buildModel(const std::string& urdf_xml, const std::string& urdf_source,
                 const MachineConfig* machine);

/// The HEAP asset files (assets/heap/) as installed with this build.
std::string defaultUrdfPath();
std::string defaultMachinePath();
/// Any file under assets/ (env WALKEX_ASSETS overrides the folder), e.g. "terrain/flat_firm.yaml".
std::string assetPath(const std::string& relative);

}  // namespace walkex::model
