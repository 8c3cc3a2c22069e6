// `walkex model-info`: a summary of the loaded machine model, as text or JSON.
#pragma once

#include <string>

#include "walkex/model/model.hpp"

namespace walkex::harness {

/// JSON keys: n_q, n_u, n_joints, total_mass_kg, com_nominal ([x,y,z] in BASE),
/// wheel_centers_nominal (name → [x,y,z] in BASE), joints (list of {name, type, mode, encoder,
/// lower, upper, velocity, effort}; lower/upper null for continuous joints).
std::string modelInfoJson(const model::Model& model);
/// The same facts as an aligned, human-readable table.
std::string modelInfoText(const model::Model& model);

}  // namespace walkex::harness
