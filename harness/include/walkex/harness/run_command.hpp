// `walkex run <scenario.yaml> [--controller wbc|joint-pd] [--out DIR]`: terrain + twin + scripted
// reference + controller in closed loop. Writes log.csv (one row per control tick) and run.json
// (`passed`, `failures`, `metrics`; thresholds from the scenario's `pass`).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace walkex::harness {

struct RunCommand {
  std::string scenario_path;
  std::string controller;  ///< wbc or joint-pd; "" → the scenario's `controller`, else wbc
  std::string out_dir = "run_out";
  std::string estimator =
      "tsif";  ///< tsif (the two-state filter) or truth (twin-provided, for debugging)
  std::string bus = "none";  ///< none: the twin directly; inproc: over the in-process CAN network
  double bus_loss = 0.0;     ///< inproc: frame loss probability, both directions
  double bus_jitter_s =
      0.0;  ///< inproc: extra delay uniform in [0, 2·jitter] (in order), both directions
  /// A comms cut of the controller → machine direction: frames sent in it are held and burst
  /// out when it ends (the stale burst). Duration 0: none.
  double bus_outage_start_s = 0.0, bus_outage_duration_s = 0.0;
  bool progress = false;  ///< a line per simulated 10 s on stderr
  /// A `walkex plan` output folder to track instead of planning again (a planned scenario only;
  /// the plan must start where this scenario's machine stands).
  std::string plan_dir;
  std::int64_t seed = -1;  ///< ≥ 0: instead of the scenario's seed
  /// `key.path=value` over the scenario's keys; `terrain.…`, `controller.…`, `planner.…` over
  /// its terrain spec's, controller.yaml's and planner.yaml's (docs/configuration.md).
  std::vector<std::string> set;
  std::string controller_config;  ///< a controller.yaml instead of the assets'
  bool write_log = true;          ///< false: run.json only (a sweep's runs; replay for the log)
  std::string planner_config;     ///< a planner.yaml instead of the assets'
  /// `walkex run`'s own: the outputs staged beside --out and renamed over it at the end (a
  /// reused --out holds one run; an unwritable one fails before the simulation), and SIGINT /
  /// SIGTERM stop the loop at the next tick with what ran written (run.json `interrupted`).
  /// A sweep's runs write into their sample's folder as they are.
  bool own_out_dir = false;
};

/// Runs it; returns run.json's content. Throws on bad inputs (nothing written then).
nlohmann::json runScenario(const RunCommand& cmd);
/// `walkex demo`: drive_over_bump with wbc and with joint-pd; the two metric rows side by side.
/// `wbc_passed`, when given, is set to the WBC run's verdict (the CLI's exit code 3 when it fails).
std::string runDemo(const std::string& out_dir, bool* wbc_passed = nullptr);
/// For the CLI: runs and returns a one-paragraph summary.
std::string runCommandSummary(const RunCommand& cmd, bool& passed);
/// `walkex run`: runs, writes the summary to `out`; the exit code (0 passed, 3 failed, 128 + the
/// signal when SIGINT or SIGTERM stopped it).
int runAndReport(const RunCommand& cmd, std::ostream& out);

}  // namespace walkex::harness
