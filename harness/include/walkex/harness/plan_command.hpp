// Planned maneuvers in the harness: `walkex plan SCENARIO --out DIR` (plan.json + plan.csv), and
// the reference `walkex run` tracks when a scenario asks for a planned maneuver.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "walkex/harness/scenario.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/model.hpp"
#include "walkex/plan/planner.hpp"
#include "walkex/terrain/generate.hpp"

namespace walkex::harness {

struct PlannedManeuver {
  interface::Reference reference;  ///< starts after the scenario's start delay
  plan::Plan plan;
  plan::DriveGoal goal;
  plan::PlannerConfig planner_config;  ///< what it was planned with
};

/// Plans the scenario's maneuver from q0 on the terrain's map (what the planner knows).
/// `warm`: a previous plan's node values to start from (Planner::drive / step). `progress`: where
/// the solve says how far it is (progressPrinter), or nothing. `planner_config`: a planner.yaml
/// to plan with (empty: the assets'). `leave_out`: constraints to solve without
/// (PlannerConfig::leave_out; a diagnosis, its plan not one to run). `planner_overrides`: values
/// over planner.yaml's (`walkex run --set planner.…`).
PlannedManeuver planScenario(const model::Model& model, const terrain::Terrain& terrain,
                             const Scenario& scenario, const Eigen::VectorXd& q0, double control_dt,
                             const plan::Plan* warm = nullptr,
                             const plan::nlp::ProgressFn& progress = {},
                             const std::string& planner_config = {},
                             const std::vector<std::string>& leave_out = {},
                             const std::vector<config::Override>& planner_overrides = {});
/// A line to `out` at the first iteration and then at most every `every_s` of the solve:
/// "<prefix>iteration 250, cost 2.234, constraint violation 1.7e-03, 8 s".
plan::nlp::ProgressFn progressPrinter(std::ostream& out, std::string prefix, double every_s = 5.0);
/// solve_time_s, iterations, status, max_constraint_violation, final_cost, costs, goal, …
nlohmann::json planSummary(const PlannedManeuver& m);

/// A `walkex plan` output folder read back for `walkex run --plan`: plan.csv's reference and
/// plan.json's figures. A plan solved with constraints left out (plan.json's left_out) is
/// refused: it breaks them.
struct SavedPlan {
  interface::Reference reference;
  nlohmann::json summary;  ///< plan.json, with `from`: the folder
  bool converged = false;
};
/// Reads DIR/plan.json and DIR/plan.csv and checks them against each other: every row of plan.csv
/// (plan_file.hpp's checks: finite, uniform increasing times, unit quaternions, joint limits) and
/// as many rows as plan.json's duration. Throws std::invalid_argument naming the file, its row and
/// the field. The field runner's pre-flight reads a plan with it.
SavedPlan readSavedPlan(const std::string& dir, const model::Model& model);
/// readSavedPlan, then checks that the plan starts where the machine stands
/// (q_start): within `kSavedPlanStartTolerance` on every coordinate of q (m, quaternion
/// components, rad). Throws std::invalid_argument naming the folder, the file or the coordinate.
SavedPlan loadSavedPlan(const std::string& dir, const model::Model& model,
                        const Eigen::VectorXd& q_start);
/// A plan tracked from elsewhere than its start would begin with a jump the controller must catch;
/// 1 cm / 0.01 rad is well inside what it tracks (docs/harness.md).
inline constexpr double kSavedPlanStartTolerance = 0.01;

struct PlanCommand {
  std::string scenario_path;
  std::string out_dir = "walkex_plan";
  std::string
      warm_dir;  ///< a previous `walkex plan` folder whose plan_nodes.json the solve starts from
  std::string
      planner_config;  ///< a planner.yaml to plan with instead of the assets' (empty: theirs)
  std::vector<std::string>
      leave_out;          ///< constraints to solve without (plan::kLeaveOut): a diagnosis
  bool progress = false;  ///< the solve's progress on stderr
};
/// Plans, writes DIR/plan.json, DIR/plan.csv and DIR/plan_nodes.json; returns plan.json's
/// content (with `warm_start`: from where, and whether its shape fitted this problem).
nlohmann::json runPlanCommand(const PlanCommand& cmd);

}  // namespace walkex::harness
