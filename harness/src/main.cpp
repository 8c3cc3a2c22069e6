// The walkex command-line tool. Each subcommand is a thin layer over a library call; errors in
// files or options are printed on one line and give a non-zero exit code.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "walkex/harness/can_commands.hpp"
#include "walkex/harness/ecu_sim_command.hpp"
#include "walkex/harness/field_command.hpp"
#include "walkex/harness/model_info.hpp"
#include "walkex/harness/plan_command.hpp"
#include "walkex/harness/rehearsal_report.hpp"
#include "walkex/harness/run_command.hpp"
#include "walkex/harness/terrain_command.hpp"
#include "walkex/harness/twin_command.hpp"
#include "walkex/model/load.hpp"

namespace {

struct ModelFiles {
  std::string urdf = walkex::model::defaultUrdfPath();
  std::string machine = walkex::model::defaultMachinePath();
};

void addModelOptions(CLI::App* cmd, ModelFiles& files) {
  cmd->add_option("--urdf", files.urdf, "machine URDF")->capture_default_str();
  cmd->add_option("--machine", files.machine, "machine.yaml (actuation, limits, hydraulics)")
      ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "walkex: planning and control for legged-wheeled walking excavators, and their digital "
      "twin.\nRun './walkex test' for the test suite and './walkex bench' for benchmarks.",
      "walkex"};
  app.require_subcommand(1);

  ModelFiles files;
  bool json = false;
  auto* info = app.add_subcommand(
      "model-info",
      "Print the machine model: joints with mode, encoder and limits; total mass; CoM and wheel "
      "centres at the nominal posture; n_q, n_u.");
  info->add_flag("--json", json, "print JSON instead of a table");
  addModelOptions(info, files);

  std::string demo_out = "demo_out";
  auto* demo = app.add_subcommand(
      "demo",
      "The main job: drive_over_bump (an unmapped 0.15 m bump under the LF wheel) with the "
      "whole-body controller and with the joint-pd baseline; prints their metrics side by side "
      "and writes both runs under --out.");
  demo->add_option("--out", demo_out, "output folder (created)")->capture_default_str();

  walkex::harness::TerrainCommand terrain_cmd;
  auto* terrain = app.add_subcommand(
      "terrain",
      "Generate a terrain from a spec (assets/terrain/*.yaml) and write its truth and the "
      "planner's map as 16-bit PGM and PNG and CSV, with terrain.json describing them.");
  terrain->add_option("spec", terrain_cmd.spec_path, "terrain spec (YAML)")->required();
  terrain->add_option("--seed", terrain_cmd.seed, "seed for noise and drawn features")
      ->capture_default_str();
  terrain->add_option("--out", terrain_cmd.out_dir, "output folder (created)")
      ->capture_default_str();

  walkex::harness::TwinCommand twin_cmd;
  auto* twin = app.add_subcommand(
      "twin",
      "Drop the machine at the nominal posture on a terrain and hold it with joint-level PD "
      "commands through the hydraulic actuators (no whole-body control); write log.csv and "
      "run.json (metrics: realtime_factor, final_base_pose, base_speed_final_mps, "
      "wheel_normal_force_n, wheel_sinkage_m, total_normal_force_over_weight).");
  twin->add_option("--terrain", twin_cmd.terrain_path,
                   "terrain spec (YAML), e.g. assets/terrain/flat_firm.yaml")
      ->required();
  twin->add_option("--seed", twin_cmd.seed, "seed for the terrain and the sensor noise")
      ->capture_default_str();
  twin->add_option("--duration", twin_cmd.duration_s, "simulated time, s")->capture_default_str();
  twin->add_option("--out", twin_cmd.out_dir, "output folder (created)")->capture_default_str();

  walkex::harness::PlanCommand plan_cmd;
  plan_cmd.progress = true;
  auto* plan = app.add_subcommand(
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
  plan->add_option("scenario", plan_cmd.scenario_path,
                   "scenario file (YAML), e.g. assets/scenarios/plan_drive_crab.yaml")
      ->required();
  plan->add_option("--out", plan_cmd.out_dir, "output folder (created)")->capture_default_str();
  plan->add_option("--warm", plan_cmd.warm_dir,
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
  plan->add_option(
          "--planner", plan_cmd.planner_config,
          "a planner configuration to plan with instead of the assets' plan/planner.yaml (a copy "
          "with "
          "other weights, limits or Ipopt options; plan.json's planner_config names the one used)")
      ->check(CLI::ExistingFile);
  plan->add_option("--leave-out", plan_cmd.leave_out,
                   "solve without this constraint (repeatable; side_slip: the rolling rows along "
                   "the axle, the spin "
                   "rows stay). A diagnosis of which rows cost the solve its iterations "
                   "(docs/plan.md \"What the "
                   "iterations are\"): the plan breaks them, plan.json's left_out says so, and "
                   "`walkex run --plan` "
                   "refuses it")
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(walkex::plan::kLeaveOut),
                                                     std::end(walkex::plan::kLeaveOut))))
      ->take_all();

  walkex::harness::RunCommand run_cmd;
  auto* run = app.add_subcommand(
      "run",
      "Run a scenario (assets/scenarios/*.yaml) in closed loop: terrain, digital twin, a scripted "
      "or planned reference (a planned maneuver is planned first) and controller. A plan is played "
      "on the reference clock: slower while the base is behind it (controller.yaml's "
      "reference_pace). Writes log.csv and run.json (passed, failures, metrics); the exit code is "
      "0 "
      "when the scenario's pass thresholds hold, 3 when they do not.");
  run->add_option("scenario", run_cmd.scenario_path, "scenario file (YAML)")->required();
  run->add_option("--controller", run_cmd.controller,
                  "wbc (whole-body control) or joint-pd (the baseline)")
      ->capture_default_str()
      ->check(CLI::IsMember({"wbc", "joint-pd"}));
  run->add_option("--out", run_cmd.out_dir, "output folder (created)")->capture_default_str();
  run->add_option(
         "--bus", run_cmd.bus,
         "none (the twin in-process), inproc (controller → CAN codec → in-process bus → ECU "
         "emulator → "
         "twin, logged to can.log) or udp (the same over loopback UDP in cannelloni's format)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "inproc", "udp"}));
  run->add_option("--estimator", run_cmd.estimator,
                  "tsif (the two-state filter on the sensors: IMUs, RTK-GNSS, stance-wheel "
                  "kinematics; run.json gains est_* "
                  "metrics) or truth (the twin's base state, delayed and noisy; for debugging the "
                  "controller)")
      ->capture_default_str()
      ->check(CLI::IsMember({"truth", "tsif"}));
  run->add_option("--bus-loss", run_cmd.bus_loss,
                  "inproc: frame loss probability in both directions")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  run->add_option("--bus-jitter", run_cmd.bus_jitter_s,
                  "inproc: extra frame delay, uniform in [0, 2·jitter] s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  run->add_option(
      "--plan", run_cmd.plan_dir,
      "a `walkex plan` output folder (plan.json, plan.csv) to track instead of planning again — "
      "for a "
      "planned scenario, and refused unless the plan starts where this scenario's machine stands "
      "(the same terrain, seed and start); e.g. one plan run over several seeds' copies");
  run_cmd.progress = true;

  double can_rate = 100.0, can_bitrate = 1e6;
  auto* can_load = app.add_subcommand(
      "can-load", "Worst-case load of each CAN bus for the machine's message set (docs/can.md).");
  can_load->add_option("--rate", can_rate, "control rate, Hz")->capture_default_str();
  can_load->add_option("--bitrate", can_bitrate, "bus bitrate, bit/s")->capture_default_str();
  auto* can_table = app.add_subcommand(
      "can-table", "Print the CAN message set as the Markdown table of docs/can.md.");
  std::string replay_log;
  int replay_limit = 0;
  auto* can_replay = app.add_subcommand("can-replay",
                                        "Decode a candump -l log (e.g. the can.log of `walkex run "
                                        "--bus inproc`) with the message set.");
  can_replay->add_option("log", replay_log, "candump -l log file")->required();
  can_replay->add_option("--limit", replay_limit, "show at most N frames (0: all)")
      ->capture_default_str();

  walkex::harness::EcuSimCommand ecu_cmd;
  auto* ecu_sim = app.add_subcommand("ecu-sim",
                                     "The digital twin behind the machine's ECUs on a CAN "
                                     "transport, in wall-clock time (physics at 1 kHz "
                                     "on absolute deadlines): feedback, IMUs, GNSS, machine state, "
                                     "heartbeats and the machine-side watchdog. "
                                     "The partner of `walkex field` for rehearsals. Runs until "
                                     "SIGINT/SIGTERM or --duration; writes "
                                     "truth.csv (the twin's state at 100 Hz on CLOCK_MONOTONIC) "
                                     "and ecu.json (state changes, each safe "
                                     "state with its delay after the last valid command).");
  ecu_sim
      ->add_option("--bus", ecu_cmd.bus,
                   "udp:ADDR:PORT — the field runner's PORT (the machine side uses PORT+1, PORT+3)")
      ->capture_default_str();
  ecu_sim->add_option("--scenario", ecu_cmd.scenario_path,
                      "scenario whose terrain and seed to use (default: stand_flat)");
  ecu_sim->add_option("--seed", ecu_cmd.seed,
                      "seed for terrain and sensor noise (default: the scenario's)");
  ecu_sim
      ->add_option("--duration", ecu_cmd.duration_s,
                   "stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  ecu_sim
      ->add_option("--watchdog", ecu_cmd.watchdog_s,
                   "machine-side watchdog: no valid command for this long → safe state, s")
      ->capture_default_str();
  ecu_sim
      ->add_option(
          "--spin", ecu_cmd.spin_s,
          "wake this long before each physics step and poll the clock, s (an idle CPU wakes late)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.001));
  ecu_sim->add_option(
      "--fault", ecu_cmd.faults,
      "inject a fault (repeatable): encoder-offset:JOINT:VALUE (that encoder reads VALUE more), "
      "estop-at:SECONDS (the operator panel presses the e-stop that long after the ECUs armed)");
  ecu_sim->add_option("--out", ecu_cmd.out_dir, "output folder (created)")->capture_default_str();

  walkex::harness::FieldCommand field_cmd;
  auto* field = app.add_subcommand(
      "field",
      "The real-time control executive: listens to the bus, prints a go/no-go pre-flight table, "
      "waits for "
      "the operator's 'yes', then runs the plan at the control rate (SCHED_FIFO and mlockall when "
      "permitted) and stops in a controlled way. Writes run.json, log.csv, can.log (candump -l) "
      "and "
      "reference.csv to --out. Exit code: 0 plan end, 1 error, 4 pre-flight no-go, 5 declined, 10 "
      "operator stop (SIGINT/SIGTERM), 11 e-stop, 12 estimator failure, 13 link lost.");
  field
      ->add_option(
          "--bus", field_cmd.bus,
          "socketcan:IF0[,IF1] (the machine) or udp:ADDR:PORT (a bridge, or walkex ecu-sim)")
      ->capture_default_str();
  auto* plan_opt = field->add_option("--plan", field_cmd.plan_dir,
                                     "a `walkex plan` output folder (its plan.csv)");
  auto* maneuver_opt = field->add_option("--maneuver", field_cmd.maneuver,
                                         "a scripted maneuver: a scenario file or name (e.g. "
                                         "drive_over_bump), from where the machine stands");
  plan_opt->excludes(maneuver_opt);
  field->add_flag("--dry-run", field_cmd.dry_run,
                  "everything except sending commands (they go to can.log only)");
  field->add_flag("--yes", field_cmd.yes, "start without asking (scripted runs)");
  field->add_option("--preflight", field_cmd.preflight_s, "how long to listen before the checks, s")
      ->capture_default_str();
  field
      ->add_option("--stop-hold", field_cmd.stop_hold_s,
                   "how long the controlled stop is commanded, s")
      ->capture_default_str();
  field->add_option("--priority", field_cmd.priority, "SCHED_FIFO priority of the control loop")
      ->capture_default_str()
      ->check(CLI::Range(1, 99));
  field
      ->add_option("--spin", field_cmd.spin_s,
                   "wake this long before each tick's deadline and poll the clock, s (an idle CPU "
                   "— a deep C-state, a "
                   "virtual machine's halted vCPU — wakes late; docs/field.md)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.01));
  field
      ->add_option("--start-xy-tolerance", field_cmd.limits.start_xy_m,
                   "the plan's start against the machine, m")
      ->capture_default_str();
  field->add_option("--start-yaw-tolerance", field_cmd.limits.start_yaw_deg, "… yaw, deg")
      ->capture_default_str();
  field->add_option("--out", field_cmd.out_dir, "output folder (created)")->capture_default_str();

  walkex::harness::RehearsalReportCommand report_cmd;
  auto* report = app.add_subcommand("rehearsal-report",
                                    "Judge a two-process rehearsal like `walkex run`: the twin's "
                                    "truth from ecu-sim's folder against the "
                                    "field runner's log and reference, the scenario's pass "
                                    "thresholds, the real-time figures. Writes "
                                    "rehearsal.json; exit code 0 when it passed, 3 when not.");
  report->add_option("--field", report_cmd.field_dir, "the field runner's --out folder")
      ->required();
  report->add_option("--sim", report_cmd.sim_dir, "the ecu-sim's --out folder")->required();
  report
      ->add_option("--scenario", report_cmd.scenario_path,
                   "the scenario whose pass thresholds apply")
      ->required();
  report->add_option("--out", report_cmd.out, "where to write (default: FIELD/rehearsal.json)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*terrain) {
      std::cout << walkex::harness::runTerrainCommand(terrain_cmd);
      return 0;
    }
    if (*can_load) {
      std::cout << walkex::harness::canLoadText(can_rate, can_bitrate);
      return 0;
    }
    if (*can_replay) {
      std::cout << walkex::harness::canReplayText(replay_log, replay_limit);
      return 0;
    }
    if (*can_table) {
      std::cout << walkex::harness::canTableText();
      return 0;
    }
    if (*ecu_sim) {
      walkex::harness::runEcuSim(ecu_cmd);
      return 0;
    }
    if (*field) {
      const walkex::harness::FieldOutcome o = walkex::harness::runField(field_cmd);
      std::cerr << "walkex field: " << o.reason << "\n";
      return o.exit_code;
    }
    if (*report) {
      const nlohmann::json r = walkex::harness::rehearsalReport(report_cmd);
      const auto& m = r["metrics"];
      std::printf(
          "%s: %s; roll max %.2f°, pitch max %.2f°, height err RMS %.3f m, xy err RMS %.3f m\n",
          r["scenario"].get<std::string>().c_str(), r["passed"].get<bool>() ? "PASSED" : "FAILED",
          m["base_roll_max_deg"].get<double>(), m["base_pitch_max_deg"].get<double>(),
          m["base_height_err_rms_m"].get<double>(), m["base_xy_err_rms_m"].get<double>());
      if (r.contains("timing"))
        std::printf(
            "  tick lateness p50 %.3f ms, p99 %.3f ms, max %.3f ms; %lld deadline misses (%.3f "
            "%%)\n",
            r["timing"]["tick_lateness_ms_p50"].get<double>(),
            r["timing"]["tick_lateness_ms_p99"].get<double>(),
            r["timing"]["tick_lateness_ms_max"].get<double>(),
            r["timing"]["deadline_misses"].get<long long>(),
            100 * r["timing"]["deadline_miss_ratio"].get<double>());
      for (const auto& f : r["failures"])
        std::printf("  failure: %s\n", f.get<std::string>().c_str());
      return r["passed"].get<bool>() ? 0 : 3;
    }
    if (*plan) {
      const nlohmann::json j = walkex::harness::runPlanCommand(plan_cmd);
      const auto& sc = j["self_collision"];
      const double solve_s = j["solve_time_s"].get<double>();
      const std::string in_solver = j["linear_solver_time_s"].is_number()
                                        ? ", " +
                                              std::to_string(static_cast<int>(std::lround(
                                                  100.0 * j["linear_solver_time_s"].get<double>() /
                                                  std::max(solve_s, 1e-9)))) +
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
          plan_cmd.scenario_path.c_str(), j["status"].get<std::string>().c_str(), solve_s,
          iterations, of_them.c_str(), j["time_per_iteration_ms"].get<double>(),
          solve_s > 0.0 ? 100.0 * j["evaluation_time_s"].get<double>() / solve_s : 0.0,
          in_solver.c_str(), j["max_constraint_violation"].get<double>(),
          j["final_cost"].get<double>(), sc["closest_m"].get<double>(),
          sc["links"][0].get<std::string>().c_str(), sc["links"][1].get<std::string>().c_str(),
          sc["at_s"].get<double>(), sc["min_distance_m"].get<double>(), plan_cmd.out_dir.c_str());
      if (j.contains("warm_start") && !j["warm_start"]["used"].get<bool>())
        std::printf("  warm start not used: %s\n",
                    j["warm_start"]["why_not"].get<std::string>().c_str());
      if (!plan_cmd.leave_out.empty())
        std::printf(
            "  solved with %s left out: a diagnosis; `walkex run --plan` refuses this plan\n",
            j["left_out"].dump().c_str());
      return j["converged"].get<bool>() ? 0 : 3;
    }
    if (*run) {
      bool passed = false;
      std::cout << walkex::harness::runCommandSummary(run_cmd, passed);
      return passed ? 0 : 3;
    }
    if (*twin) {
      std::cout << walkex::harness::runTwinCommand(twin_cmd);
      return 0;
    }
    if (*demo) {
      std::cout << walkex::harness::runDemo(demo_out);
      return 0;
    }
    const walkex::model::Model model = walkex::model::loadModel(files.urdf, files.machine);
    if (*info) {
      std::cout << (json ? walkex::harness::modelInfoJson(model)
                         : walkex::harness::modelInfoText(model));
    }
  } catch (const std::exception& e) {
    std::cerr << "walkex: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
