// The subcommands of the field crew and their rehearsals: ecu-sim, field, rehearsal-report.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "walkex/harness/ecu_sim_command.hpp"
#include "walkex/harness/field_command.hpp"
#include "walkex/harness/rehearsal_report.hpp"

namespace walkex::harness::cli {
namespace {

/// The rehearsal's verdict and its figures, one paragraph.
int printRehearsal(const RehearsalReportCommand& cmd) {
  const nlohmann::json r = rehearsalReport(cmd);
  const auto& m = r["metrics"];
  std::printf("%s: %s; roll max %.2f°, pitch max %.2f°, height err RMS %.3f m, xy err RMS %.3f m\n",
              r["scenario"].get<std::string>().c_str(),
              r["passed"].get<bool>() ? "PASSED" : "FAILED", m["base_roll_max_deg"].get<double>(),
              m["base_pitch_max_deg"].get<double>(), m["base_height_err_rms_m"].get<double>(),
              m["base_xy_err_rms_m"].get<double>());
  if (r.contains("timing"))
    std::printf(
        "  tick lateness p50 %.3f ms, p99 %.3f ms, max %.3f ms; %lld deadline misses (%.3f "
        "%%)\n",
        r["timing"]["tick_lateness_ms_p50"].get<double>(),
        r["timing"]["tick_lateness_ms_p99"].get<double>(),
        r["timing"]["tick_lateness_ms_max"].get<double>(),
        r["timing"]["deadline_misses"].get<long long>(),
        100 * r["timing"]["deadline_miss_ratio"].get<double>());
  for (const auto& f : r["failures"]) std::printf("  failure: %s\n", f.get<std::string>().c_str());
  return r["passed"].get<bool>() ? 0 : 3;
}

}  // namespace

Subcommand addEcuSim(CLI::App& app) {
  auto cmd = std::make_shared<EcuSimCommand>();
  auto* sub = app.add_subcommand("ecu-sim",
                                 "The digital twin behind the machine's ECUs on a CAN "
                                 "transport, in wall-clock time (physics at 1 kHz "
                                 "on absolute deadlines): feedback, IMUs, GNSS, machine state, "
                                 "heartbeats and the machine-side watchdog. "
                                 "The partner of `walkex field` for rehearsals. Runs until "
                                 "SIGINT/SIGTERM or --duration; writes "
                                 "truth.csv (the twin's state at 100 Hz on CLOCK_MONOTONIC) "
                                 "and ecu.json (state changes, each safe "
                                 "state with its delay after the last valid command).");
  sub->add_option("--bus", cmd->bus,
                  "udp:ADDR:PORT — the field runner's PORT (the machine side uses PORT+1, PORT+3)")
      ->capture_default_str();
  sub->add_option("--scenario", cmd->scenario_path,
                  "scenario whose terrain and seed to use (default: stand_flat)");
  sub->add_option("--seed", cmd->seed,
                  "seed for terrain and sensor noise (default: the scenario's)");
  sub->add_option("--duration", cmd->duration_s,
                  "stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--watchdog", cmd->watchdog_s,
                  "machine-side watchdog: no valid command for this long → safe state, s")
      ->capture_default_str();
  sub->add_option(
         "--spin", cmd->spin_s,
         "wake this long before each physics step and poll the clock, s (an idle CPU wakes late)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.001));
  sub->add_option(
      "--fault", cmd->faults,
      "inject a fault (repeatable): encoder-offset:JOINT:VALUE (that encoder reads VALUE more), "
      "estop-at:SECONDS (the operator panel presses the e-stop that long after the ECUs armed)");
  sub->add_option("--out", cmd->out_dir, "output folder (created)")->capture_default_str();

  return {sub, [cmd] {
            runEcuSim(*cmd);
            return 0;
          }};
}

Subcommand addField(CLI::App& app) {
  auto cmd = std::make_shared<FieldCommand>();
  auto* sub = app.add_subcommand(
      "field",
      "The real-time control executive: listens to the bus, prints a go/no-go pre-flight table, "
      "waits for "
      "the operator's 'yes', then runs the plan at the control rate (SCHED_FIFO and mlockall when "
      "permitted) and stops in a controlled way. Writes run.json, log.csv, can.log (candump -l) "
      "and "
      "reference.csv to --out. Exit code: 0 plan end, 1 error, 4 pre-flight no-go, 5 declined, 10 "
      "operator stop (SIGINT/SIGTERM), 11 e-stop, 12 estimator failure, 13 link lost.");
  sub->add_option(
         "--bus", cmd->bus,
         "socketcan:IF0[,IF1] (the machine) or udp:ADDR:PORT (a bridge, or walkex ecu-sim)")
      ->capture_default_str();
  auto* plan_opt =
      sub->add_option("--plan", cmd->plan_dir, "a `walkex plan` output folder (its plan.csv)");
  auto* maneuver_opt = sub->add_option("--maneuver", cmd->maneuver,
                                       "a scripted maneuver: a scenario file or name (e.g. "
                                       "drive_over_bump), from where the machine stands");
  plan_opt->excludes(maneuver_opt);
  sub->add_flag("--dry-run", cmd->dry_run,
                "everything except sending commands (they go to can.log only)");
  sub->add_flag("--yes", cmd->yes, "start without asking (scripted runs)");
  sub->add_option("--preflight", cmd->preflight_s, "how long to listen before the checks, s")
      ->capture_default_str();
  sub->add_option("--stop-hold", cmd->stop_hold_s, "how long the controlled stop is commanded, s")
      ->capture_default_str();
  sub->add_option("--priority", cmd->priority, "SCHED_FIFO priority of the control loop")
      ->capture_default_str()
      ->check(CLI::Range(1, 99));
  sub->add_option("--spin", cmd->spin_s,
                  "wake this long before each tick's deadline and poll the clock, s (an idle CPU "
                  "— a deep C-state, a "
                  "virtual machine's halted vCPU — wakes late; docs/field.md)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.01));
  sub->add_option("--start-xy-tolerance", cmd->limits.start_xy_m,
                  "the plan's start against the machine, m")
      ->capture_default_str();
  sub->add_option("--start-yaw-tolerance", cmd->limits.start_yaw_deg, "… yaw, deg")
      ->capture_default_str();
  sub->add_option("--out", cmd->out_dir, "output folder (created)")->capture_default_str();

  return {sub, [cmd] {
            const FieldOutcome o = runField(*cmd);
            std::cerr << "walkex field: " << o.reason << "\n";
            return o.exit_code;
          }};
}

Subcommand addRehearsalReport(CLI::App& app) {
  auto cmd = std::make_shared<RehearsalReportCommand>();
  auto* sub = app.add_subcommand("rehearsal-report",
                                 "Judge a two-process rehearsal like `walkex run`: the twin's "
                                 "truth from ecu-sim's folder against the "
                                 "field runner's log and reference, the scenario's pass "
                                 "thresholds, the real-time figures. Writes "
                                 "rehearsal.json; exit code 0 when it passed, 3 when not.");
  sub->add_option("--field", cmd->field_dir, "the field runner's --out folder")->required();
  sub->add_option("--sim", cmd->sim_dir, "the ecu-sim's --out folder")->required();
  sub->add_option("--scenario", cmd->scenario_path, "the scenario whose pass thresholds apply")
      ->required();
  sub->add_option("--out", cmd->out, "where to write (default: FIELD/rehearsal.json)");

  return {sub, [cmd] { return printRehearsal(*cmd); }};
}

}  // namespace walkex::harness::cli
