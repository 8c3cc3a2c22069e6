// The subcommands that plan and run a scenario: plan, run.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <iterator>
#include <memory>

#include "commands.hpp"
#include "walkex/harness/plan_command.hpp"
#include "walkex/harness/run_command.hpp"

namespace walkex::harness::cli {
namespace {

/// One paragraph about a plan: how the solve went, the arm's closest approach, what was left out.
int printPlanSummary(const nlohmann::json& j, const PlanCommand& cmd) {
  const auto& sc = j["self_collision"];
  const double solve_s = j["solve_time_s"].get<double>();
  const std::string in_solver =
      j["linear_solver_time_s"].is_number()
          ? ", " +
                std::to_string(static_cast<int>(std::lround(
                    100.0 * j["linear_solver_time_s"].get<double>() / std::max(solve_s, 1e-9)))) +
                " % in the linear solver"
          : "";
  const int newton = j["newton_iterations"].get<int>();
  const int iterations = j["iterations"].get<int>();
  const std::string of_them = newton == iterations && newton > 0 ? " with the exact Hessian"
                              : newton > 0
                                  ? ", " + std::to_string(newton) + " with the exact Hessian"
                                  : "";
  std::printf(
      "%s: %s in %.3f s, %d iterations%s (%.2f ms each; %.0f %% in the problem's "
      "evaluations%s), max constraint violation %.2e, final cost %.4g\n"
      "  arm closest to the body and front legs: %.3f m (%s – %s at %.2f s; at least %.2f m)\n "
      " → %s/\n",
      cmd.scenario_path.c_str(), j["status"].get<std::string>().c_str(), solve_s, iterations,
      of_them.c_str(), j["time_per_iteration_ms"].get<double>(),
      solve_s > 0.0 ? 100.0 * j["evaluation_time_s"].get<double>() / solve_s : 0.0,
      in_solver.c_str(), j["max_constraint_violation"].get<double>(), j["final_cost"].get<double>(),
      sc["closest_m"].get<double>(), sc["links"][0].get<std::string>().c_str(),
      sc["links"][1].get<std::string>().c_str(), sc["at_s"].get<double>(),
      sc["min_distance_m"].get<double>(), cmd.out_dir.c_str());
  if (j.contains("warm_start") && !j["warm_start"]["used"].get<bool>())
    std::printf("  warm start not used: %s\n",
                j["warm_start"]["why_not"].get<std::string>().c_str());
  if (!cmd.leave_out.empty())
    std::printf("  solved with %s left out: a diagnosis; `walkex run --plan` refuses this plan\n",
                j["left_out"].dump().c_str());
  if (j.value("interrupted", false)) {
    const int sig = j["signal"] == "SIGINT" ? SIGINT : SIGTERM;
    std::printf("  interrupted by %s: the iterate it had reached is written, not converged\n",
                j["signal"].get<std::string>().c_str());
    return 128 + sig;
  }
  return j["converged"].get<bool>() ? 0 : 3;
}

}  // namespace

Subcommand addPlan(CLI::App& app) {
  auto cmd = std::make_shared<PlanCommand>();
  cmd->progress = true;
  auto* sub = app.add_subcommand(
      "plan",
      "Plan a scenario's maneuver (reference type plan_drive or plan_step) with the whole-body "
      "planner "
      "on the terrain's map, from where the machine stands. Writes plan.json (status, "
      "solve_time_s, "
      "iterations, newton_iterations (of them, with the exact Hessian: all, as planner.yaml ships) "
      "and phases (each Ipopt run), "
      "regularized_iterations (those whose step Ipopt's inertia correction regularized), "
      "max_constraint_violation, final_cost, costs, self_collision: the arm's closest "
      "approach to the body and front legs over the plan, by FCL), plan.csv (the reference at the "
      "control rate) and plan_nodes.json (the solve's node values and multipliers: a later solve's "
      "--warm start); the solve's progress goes to stderr every 5 s; the exit code is 0 when Ipopt "
      "converged, 3 when it did not.");
  sub->add_option("scenario", cmd->scenario_path,
                  "scenario file (YAML), e.g. assets/scenarios/plan_drive_crab.yaml")
      ->required();
  sub->add_option("--out", cmd->out_dir, "output folder (created)")->capture_default_str();
  sub->add_option("--warm", cmd->warm_dir,
                  "a previous `walkex plan` folder: the solve starts from its plan_nodes.json (a "
                  "plan of the same "
                  "maneuver; one to another goal is bent onto this goal, and one of another "
                  "duration, such as a "
                  "drive to a nearby goal, is resampled onto this one's; a file without "
                  "duration_s must have this "
                  "plan's nodes, otherwise it is said so in plan.json's warm_start and the solve "
                  "starts from the "
                  "straight-line guess; with this plan's nodes the file's multipliers start it "
                  "too, in the Newton phase)");
  sub->add_option(
         "--planner", cmd->planner_config,
         "a planner configuration to plan with instead of the assets' plan/planner.yaml (a copy "
         "with "
         "other weights, limits or Ipopt options; plan.json's planner_config names the one used)")
      ->check(CLI::ExistingFile);
  sub->add_option("--leave-out", cmd->leave_out,
                  "solve without this constraint (repeatable; side_slip: the rolling rows along "
                  "the axle, the spin "
                  "rows stay). A diagnosis of which rows cost the solve its iterations "
                  "(docs/plan-decisions.md \"What the "
                  "iterations are\"): the plan breaks them, plan.json's left_out says so, and "
                  "`walkex run --plan` "
                  "refuses it")
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(walkex::plan::kLeaveOut),
                                                     std::end(walkex::plan::kLeaveOut))))
      ->take_all();

  return {sub, [cmd] { return printPlanSummary(runPlanCommand(*cmd), *cmd); }};
}

Subcommand addRun(CLI::App& app) {
  auto cmd = std::make_shared<RunCommand>();
  auto* sub = app.add_subcommand(
      "run",
      "Run a scenario (assets/scenarios/*.yaml) in closed loop: terrain, digital twin, a scripted "
      "or planned reference (a planned maneuver is planned first) and controller. A plan is played "
      "on the reference clock: slower while the base is behind it (controller.yaml's "
      "reference_pace). Writes log.csv and run.json (passed, failures, metrics); the exit code is "
      "0 "
      "when the scenario's pass thresholds hold, 3 when they do not.");
  sub->add_option("scenario", cmd->scenario_path,
                  "scenario file (YAML), or a name in assets/scenarios (drive_over_bump)")
      ->required();
  sub->add_option("--controller", cmd->controller,
                  "wbc (whole-body control) or joint-pd (the baseline); default: the scenario's "
                  "`controller`, else wbc")
      ->check(CLI::IsMember({"wbc", "joint-pd"}));
  sub->add_option("--out", cmd->out_dir, "output folder (created)")->capture_default_str();
  sub->add_option(
         "--bus", cmd->bus,
         "none (the twin in-process), inproc (controller → CAN codec → in-process bus → ECU "
         "emulator → "
         "twin, logged to can.log) or udp (the same over loopback UDP in cannelloni's format)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "inproc", "udp"}));
  sub->add_option("--estimator", cmd->estimator,
                  "tsif (the two-state filter on the sensors: IMUs, RTK-GNSS, stance-wheel "
                  "kinematics; run.json gains est_* "
                  "metrics) or truth (the twin's base state, delayed and noisy; for debugging the "
                  "controller)")
      ->capture_default_str()
      ->check(CLI::IsMember({"truth", "tsif"}));
  sub->add_option("--bus-loss", cmd->bus_loss, "inproc: frame loss probability in both directions")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--bus-jitter", cmd->bus_jitter_s,
                  "inproc: extra frame delay, uniform in [0, 2·jitter] s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option(
      "--plan", cmd->plan_dir,
      "a `walkex plan` output folder (plan.json, plan.csv) to track instead of planning again — "
      "for a "
      "planned scenario, and refused unless the plan starts where this scenario's machine stands "
      "(the same terrain, seed and start); e.g. one plan run over several seeds' copies");
  sub->add_option(
         "--seed", cmd->seed,
         "seed for the terrain, the sensor noise and the faults, instead of the scenario's")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--set", cmd->set,
                  "key.path=value over the scenario's keys (repeatable; lists indexed, e.g. "
                  "reference.speed_mps=0.3); terrain.…, controller.…, planner.… over its terrain "
                  "spec's, controller.yaml's and planner.yaml's (walkex config-keys lists them)");
  sub->add_option("--controller-config", cmd->controller_config,
                  "a controller.yaml instead of the assets' heap/controller.yaml")
      ->check(CLI::ExistingFile);
  sub->add_option("--planner", cmd->planner_config,
                  "a planner.yaml instead of the assets' plan/planner.yaml (planned maneuvers)")
      ->check(CLI::ExistingFile);
  sub->add_flag("--no-log{false}", cmd->write_log,
                "write run.json only, no log.csv (as a sweep's runs do; the log is the bulk of "
                "the output)");
  cmd->progress = true;
  cmd->own_out_dir = true;

  return {sub, [cmd] { return runAndReport(*cmd, std::cout); }};
}

}  // namespace walkex::harness::cli
