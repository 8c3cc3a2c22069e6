// A plan on disk, for the controller to load (issue [planner]): DIR/plan.csv — one row per control
// sample: t, q (the model's layout, named), u, per leg the contact point, its velocity and the
// stance flag, the shovel's position, orientation and twist — and DIR/plan.json with the solve's
// figures and what the plan is for. Nothing is lost on a failed write (written to a temporary,
// then renamed).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "walkex/interface/reference.hpp"
#include "walkex/model/model.hpp"

namespace walkex::plan {

void writePlanCsv(const std::string& path, const model::Model& model, const interface::Reference& reference);
/// Reads a plan.csv written for this model; throws std::runtime_error naming the file, line and
/// column on anything else.
interface::Reference readPlanCsv(const std::string& path, const model::Model& model);

}  // namespace walkex::plan
