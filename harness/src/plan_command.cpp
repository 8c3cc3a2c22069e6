#include "walkex/harness/plan_command.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "output.hpp"
#include "run/run_inputs.hpp"
#include "walkex/harness/provenance.hpp"
#include "walkex/harness/stop_signals.hpp"
#include "walkex/harness/world.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/plan_file.hpp"

namespace walkex::harness {

plan::nlp::ProgressFn progressPrinter(std::ostream& out, std::string prefix, double every_s) {
  auto next = std::make_shared<double>(0.0);  // the ProgressFn is copied; the schedule is shared
  return [&out, prefix = std::move(prefix), every_s, next](const plan::nlp::Progress& p) {
    if (p.seconds < *next) return;
    *next = p.seconds + every_s;
    char line[160];
    std::snprintf(line, sizeof line, "iteration %d, cost %.4g, constraint violation %.1e, %.0f s\n",
                  p.iteration, p.cost, p.constraint_violation, p.seconds);
    out << prefix << line << std::flush;
  };
}

PlannedManeuver planScenario(const model::Model& model, const terrain::Terrain& terrain,
                             const Scenario& s, const Eigen::VectorXd& q0, double control_dt,
                             const plan::Plan* warm, const plan::nlp::ProgressFn& progress,
                             const std::string& planner_config,
                             const std::vector<std::string>& leave_out,
                             const std::vector<config::Override>& planner_overrides) {
  if (!s.reference.planned())
    throw std::invalid_argument(s.source + ": reference.type: not a planned maneuver");
  const Eigen::Matrix3d R = model::baseQuaternion(q0).normalized().toRotationMatrix();
  const double yaw0 = std::atan2(R(1, 0), R(0, 0));
  PlannedManeuver m;
  plan::PlannerConfig config = plan::loadPlannerConfig(
      planner_config.empty() ? plan::defaultPlannerPath() : planner_config, planner_overrides);
  config.leave_out = leave_out;
  m.planner_config = config;
  plan::Planner planner(model, terrain.map, std::move(config));
  planner.onProgress(progress);
  planner.stopWhen([] { return stopSignal() != 0; });  // SIGINT/SIGTERM, once installed
  constexpr double kDeg = M_PI / 180.0;
  if (s.reference.type == ScenarioReference::Type::kPlanStep) {
    const auto& st = s.reference.plan_step;
    plan::StepGoal g;
    g.forward = st.forward_m, g.left = st.left_m, g.turn = st.turn_deg * kDeg, g.cycles = st.cycles,
    g.clearance = st.clearance_m;
    m.plan = planner.step(q0, g, control_dt, warm);
    m.goal.x = q0[0] + std::cos(yaw0) * st.forward_m - std::sin(yaw0) * st.left_m;
    m.goal.y = q0[1] + std::sin(yaw0) * st.forward_m + std::cos(yaw0) * st.left_m;
    m.goal.yaw = yaw0 + g.turn;
    std::vector<interface::ReferencePoint> pts = m.plan.reference.points();
    m.reference = interface::Reference(st.start_delay_s, control_dt, std::move(pts));
    return m;
  }
  const auto& d = s.reference.plan_drive;
  m.goal.x = q0[0] + std::cos(yaw0) * d.forward_m - std::sin(yaw0) * d.left_m;
  m.goal.y = q0[1] + std::sin(yaw0) * d.forward_m + std::cos(yaw0) * d.left_m;
  m.goal.yaw = yaw0 + d.turn_deg * kDeg;
  m.goal.duration = d.duration_s;
  m.plan = planner.drive(q0, m.goal, control_dt, warm);
  std::vector<interface::ReferencePoint> pts = m.plan.reference.points();
  m.reference = interface::Reference(d.start_delay_s, control_dt, std::move(pts));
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
  j["evaluation_time_s"] = r.evaluation_time_s;  // of solve_time_s, in our costs and constraints;
                                                 // the rest is Ipopt and its linear solver
  j["linear_solver"] = r.linear_solver;
  // Of solve_time_s, in our normal-equations KKT solver; null with MUMPS (not seen from here).
  j["linear_solver_time_s"] =
      r.linear_solver_s >= 0.0 ? nlohmann::json(r.linear_solver_s) : nlohmann::json(nullptr);
  if (r.linear_solver_s >= 0.0)
    j["linear_solver_calls"] = {{"factorizations", r.kkt.factorizations},
                                {"factorization_s", r.kkt.factorization_s},
                                {"singular", r.kkt.singular},
                                {"wrong_inertia", r.kkt.wrong_inertia},
                                {"solves", r.kkt.solves},
                                {"solve_s", r.kkt.solve_s}};
  j["newton_iterations"] =
      r.newton_iterations;  // of iterations, with the exact Hessian (all, or the Newton finish's)
  j["phases"] = r.phases;   // each Ipopt run: Hessian/linear solver, iterations, status
  j["regularized_iterations"] = r.regularized_iterations;  // of iterations, with a regularized
                                                           // Hessian (Ipopt's inertia correction)
  j["max_constraint_violation"] = r.max_constraint_violation;
  j["final_cost"] = r.final_cost;
  j["first_guess"] = {
      {"qp_steps", m.plan.first_guess.qp_steps},
      {"qp_iterations", m.plan.first_guess.qp_iterations},
      {"seconds", m.plan.first_guess.seconds},
      {"multipliers", m.plan.first_guess.multipliers}};  // of solve_time_s; its QP iterations are
                                                         // not in iterations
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
  j["left_out"] =
      m.plan.left_out;  // constraints solved without (`walkex plan --leave-out`): not a plan to run
  j["duration_s"] = m.plan.duration;
  j["intervals"] = m.plan.intervals;
  j["start_time_s"] = m.reference.startTime();
  j["control_period_s"] = m.reference.period();
  return j;
}

nlohmann::json runPlanCommand(const PlanCommand& cmd) {
  const Scenario sc = loadScenario(resolveScenario(cmd.scenario_path, "scenario"));
  installStopSignals();  // a SIGTERM ends the solve at its iterate, which is written, marked
  std::optional<plan::Plan> warm;
  if (!cmd.warm_dir.empty()) {
    const std::filesystem::path nodes = std::filesystem::path(cmd.warm_dir) / "plan_nodes.json";
    if (!std::filesystem::exists(nodes))
      throw std::invalid_argument("--warm: " + nodes.string() +
                                  " not found (written by `walkex plan` with the plan)");
    warm.emplace();
    try {
      warm->duration = plan::readPlanNodes(nodes.string(), warm->x, warm->xd, &warm->report.duals);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("--warm: ") + e.what());
    }
  }
  const std::unique_ptr<World> world = makeWorld(sc, sc.seed, /*with_twin=*/false);
  const model::Model& model = world->model;
  const PlannedManeuver m = planScenario(
      model, world->terrain, sc, world->start.q, 1.0 / sc.control_rate_hz, warm ? &*warm : nullptr,
      cmd.progress ? progressPrinter(std::cerr, "walkex plan: ") : plan::nlp::ProgressFn{},
      cmd.planner_config.empty() ? sc.planner_config_path : cmd.planner_config, cmd.leave_out);
  nlohmann::json j = planSummary(m);
  if (warm) {
    // multipliers: the file's multipliers started the solve too (the same nodes and rows).
    j["warm_start"] = {{"from", cmd.warm_dir},
                       {"used", m.plan.warm_started},
                       {"multipliers", m.plan.warm_multipliers}};
    if (!m.plan.warm_started)
      j["warm_start"]["why_not"] =
          std::to_string(warm->x.cols()) + " nodes of " + std::to_string(warm->x.rows()) +
          " coordinates" +
          (warm->duration > 0.0 ? "" : " and no duration_s (a file from before it was written)") +
          ", this plan " + std::to_string(m.plan.x.cols()) + " of " +
          std::to_string(m.plan.x.rows()) + ": solved from the straight-line guess";
  }
  j["command"] = "plan";
  j["scenario"] = sc.source;
  if (const int sig = stopSignal()) {
    j["interrupted"] = true;
    j["signal"] = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : std::to_string(sig);
    j["converged"] = false;
  }
  j["planner_config"] = m.planner_config.source;
  RunInputs inputs = worldInputs(sc, *world);
  inputs.add("planner", m.planner_config.source, m.planner_config);
  if (warm)
    inputs.addFile("warm", (std::filesystem::path(cmd.warm_dir) / "plan_nodes.json").string());
  j["configuration"] = inputs.json();
  j["provenance"] = provenance();
  std::filesystem::create_directories(cmd.out_dir);
  const auto out = [&](const char* name) {
    return (std::filesystem::path(cmd.out_dir) / name).string();
  };
  plan::writePlanCsv(out("plan.csv"), model, m.reference);
  plan::writePlanNodes(out("plan_nodes.json"), m.plan.x, m.plan.xd, m.plan.duration,
                       &m.plan.report.duals);
  writeAtomically(out("plan.json"), j.dump(2) + "\n");
  return j;
}

}  // namespace walkex::harness
