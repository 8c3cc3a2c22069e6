#include "walkex/harness/plan_command.hpp"

#include <cmath>
#include <filesystem>

#include "output.hpp"
#include "walkex/harness/standing_start.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/plan_file.hpp"

namespace walkex::harness {

PlannedManeuver planScenario(const model::Model& model, const terrain::Terrain& terrain, const Scenario& s,
                             const Eigen::VectorXd& q0, double control_dt) {
  if (s.motion != Scenario::Motion::kPlanDrive && s.motion != Scenario::Motion::kPlanStep)
    throw std::invalid_argument(s.source + ": reference.type: not a planned maneuver");
  const Eigen::Matrix3d R = Eigen::Quaterniond(q0[6], q0[3], q0[4], q0[5]).normalized().toRotationMatrix();
  const double yaw0 = std::atan2(R(1, 0), R(0, 0));
  PlannedManeuver m;
  const plan::Planner planner(model, terrain.map, plan::loadPlannerConfig(plan::defaultPlannerPath()));
  if (s.motion == Scenario::Motion::kPlanStep) {
    const auto& st = s.plan_step;
    plan::StepGoal g;
    g.forward = st.forward, g.left = st.left, g.turn = st.turn, g.cycles = st.cycles, g.clearance = st.clearance;
    m.plan = planner.step(q0, g, control_dt);
    m.goal.x = q0[0] + std::cos(yaw0) * st.forward - std::sin(yaw0) * st.left;
    m.goal.y = q0[1] + std::sin(yaw0) * st.forward + std::cos(yaw0) * st.left;
    m.goal.yaw = yaw0 + st.turn;
    std::vector<interface::ReferencePoint> pts = m.plan.reference.points();
    m.reference = interface::Reference(st.start_delay, control_dt, std::move(pts));
    return m;
  }
  const auto& d = s.plan_drive;
  m.goal.x = q0[0] + std::cos(yaw0) * d.forward - std::sin(yaw0) * d.left;
  m.goal.y = q0[1] + std::sin(yaw0) * d.forward + std::cos(yaw0) * d.left;
  m.goal.yaw = yaw0 + d.turn;
  m.goal.duration = d.duration;
  m.plan = planner.drive(q0, m.goal, control_dt);
  std::vector<interface::ReferencePoint> pts = m.plan.reference.points();
  m.reference = interface::Reference(d.start_delay, control_dt, std::move(pts));
  return m;
}

nlohmann::json planSummary(const PlannedManeuver& m) {
  nlohmann::json j;
  const auto& r = m.plan.report;
  j["status"] = r.status;
  j["converged"] = r.success;
  j["solve_time_s"] = r.solve_time_s;
  j["iterations"] = r.iterations;
  j["time_per_iteration_ms"] = r.iterations > 0 ? 1e3 * r.solve_time_s / r.iterations : 0.0;
  j["evaluation_time_s"] = r.evaluation_time_s;  // of solve_time_s, in our costs and constraints; the rest is Ipopt and MUMPS
  j["max_constraint_violation"] = r.max_constraint_violation;
  j["final_cost"] = r.final_cost;
  nlohmann::json costs;
  for (const auto& [name, value] : m.plan.costs) costs[name] = value;
  j["costs"] = costs;
  j["goal"] = {{"x_m", m.goal.x}, {"y_m", m.goal.y}, {"yaw_rad", m.goal.yaw}};
  const auto& sc = m.plan.self_collision;  // FCL on the URDF's shapes, every control sample
  j["self_collision"] = {{"closest_m", sc.distance},
                         {"at_s", sc.t},
                         {"links", {sc.a, sc.b}},
                         {"min_distance_m", m.plan.self_collision_min_distance},
                         {"clear", sc.distance >= m.plan.self_collision_min_distance}};
  j["duration_s"] = m.plan.duration;
  j["intervals"] = m.plan.intervals;
  j["start_time_s"] = m.reference.startTime();
  j["control_period_s"] = m.reference.period();
  return j;
}

nlohmann::json runPlanCommand(const PlanCommand& cmd) {
  const Scenario sc = loadScenario(cmd.scenario_path);
  const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  const model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  const terrain::Terrain terrain = terrain::generate(terrain::loadTerrainSpec(sc.terrain_path), sc.seed);
  const StandingStart start = settleStanding(model, terrain);
  const PlannedManeuver m = planScenario(model, terrain, sc, start.q, 1.0 / sc.control_rate_hz);
  nlohmann::json j = planSummary(m);
  j["command"] = "plan";
  j["scenario"] = sc.source;
  j["planner_config"] = plan::defaultPlannerPath();
  std::filesystem::create_directories(cmd.out_dir);
  const auto out = [&](const char* name) { return (std::filesystem::path(cmd.out_dir) / name).string(); };
  plan::writePlanCsv(out("plan.csv"), model, m.reference);
  writeAtomically(out("plan.json"), j.dump(2) + "\n");
  return j;
}

}  // namespace walkex::harness
