// A plan on disk, for the controller to load (issue [planner]): DIR/plan.csv — one row per control
// sample: t, q (the model's layout, named), u, per leg the contact point, its velocity and the
// stance flag, the shovel's position, orientation and twist — and DIR/plan.json with the solve's
// figures and what the plan is for. Nothing is lost on a failed write (written to a temporary,
// then renamed).
#pragma once

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "walkex/interface/reference.hpp"
#include "walkex/model/model.hpp"
#include "walkex/plan/nlp/duals.hpp"

namespace walkex::plan {

void writePlanCsv(const std::string& path, const model::Model& model,
                  const interface::Reference& reference);
/// Reads a plan.csv written for this model; throws std::runtime_error naming the file, line and
/// column on anything else: a cell that is not a finite number within ±1e6, times not on one
/// increasing uniform grid, a base quaternion that is not unit (±1e-3), a joint outside its
/// limits (±1e-3).
interface::Reference readPlanCsv(const std::string& path, const model::Model& model);

/// DIR/plan_nodes.json: the solve's node values (planner coordinates x = [r; roll, pitch, yaw;
/// q_j] and their rates, one column per node) over the plan's duration, what a later solve
/// warm-starts from (resampled when its nodes differ: Planner::drive).
/// `duals`, when given and not empty, are written too ("multipliers"): a later solve of the same
/// problem starts from them as well (a primal-dual warm start).
void writePlanNodes(const std::string& path, const Eigen::MatrixXd& x, const Eigen::MatrixXd& xd,
                    double duration_s, const nlp::Duals* duals = nullptr);
/// Returns the plan's duration (0 for a file written without one, before it was recorded).
/// `duals`, when given, receives the file's multipliers (left empty when it has none).
/// Throws std::runtime_error naming the file and what is wrong with it.
double readPlanNodes(const std::string& path, Eigen::MatrixXd& x, Eigen::MatrixXd& xd,
                     nlp::Duals* duals = nullptr);

}  // namespace walkex::plan
