#include "walkex/harness/run_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "output.hpp"
#include "run/bus_rig.hpp"
#include "run/run_inputs.hpp"
#include "run/run_log.hpp"
#include "staged_output.hpp"
#include "walkex/control/controller.hpp"
#include "walkex/control/estimation/truth_estimator.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
#include "walkex/harness/closed_loop.hpp"
#include "walkex/harness/fault_schedule.hpp"
#include "walkex/harness/plan_command.hpp"
#include "walkex/harness/provenance.hpp"
#include "walkex/harness/report_command.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/state_sources.hpp"
#include "walkex/harness/stop_signals.hpp"
#include "walkex/harness/world.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness {
namespace {

bool isPlanned(const Scenario& sc) { return sc.reference.planned(); }

void checkPassKeys(const Scenario& sc) {
  for (const auto& [key, value] : sc.pass) {
    const auto& names = RunMetrics::names();
    const auto& est_names = EstimatorMetrics::names();
    if (std::find(names.begin(), names.end(), key) == names.end() &&
        std::find(est_names.begin(), est_names.end(), key) == est_names.end())
      throw std::invalid_argument(sc.source + ": pass." + key +
                                  ": unknown metric (see docs/harness.md)");
  }
}

/// What `walkex run` reads before the world: the scenario with its overrides and seed, the
/// controller's configuration, and the overrides of planner.yaml for a planned maneuver.
struct RunFiles {
  Scenario scenario;
  control::ControllerConfig controller;
  std::vector<config::Override> planner;
  std::string controller_name;  ///< --controller, else the scenario's, else wbc
};

RunFiles loadRunFiles(const RunCommand& cmd) {
  std::vector<config::Override> scenario, controller, planner;
  for (const std::string& s : cmd.set) {
    config::Override o = config::parseOverride(s, "--set");
    const auto under = [&](const std::string& prefix, std::vector<config::Override>& to) {
      if (o.path.rfind(prefix, 0) != 0) return false;
      o.path.erase(0, prefix.size());
      to.push_back(o);
      return true;
    };
    if (!under("controller.", controller) && !under("planner.", planner)) scenario.push_back(o);
  }
  Scenario sc = loadScenario(resolveScenario(cmd.scenario_path, "scenario"), scenario);
  // The scenario's controller assumptions first, the command line's over them.
  std::vector<config::Override> assumed;
  for (const auto& [path, value] : sc.controller_overrides)
    assumed.push_back({path, value, path + "=" + value, sc.source + ": controller_overrides:"});
  controller.insert(controller.begin(), assumed.begin(), assumed.end());
  // The command line's files first, then the scenario's own, then the assets'.
  const std::string controller_file = !cmd.controller_config.empty() ? cmd.controller_config
                                      : !sc.controller_config_path.empty()
                                          ? sc.controller_config_path
                                          : control::defaultControllerPath();
  const std::string name = !cmd.controller.empty()  ? cmd.controller
                           : !sc.controller.empty() ? sc.controller
                                                    : "wbc";
  RunFiles f{std::move(sc), control::loadControllerConfig(controller_file, controller), planner,
             name};
  if (cmd.seed >= 0) f.scenario.seed = static_cast<std::uint64_t>(cmd.seed);
  checkPassKeys(f.scenario);
  return f;
}

/// A planned maneuver: planned first, on the map, from where the machine stands (it knows
/// nothing of the terrain's details); or a plan written before (`--plan DIR`), e.g. one plan
/// tracked over several seeds.
std::optional<SavedPlan> planFor(const RunCommand& cmd, const Scenario& sc, const World& w,
                                 RunInputs& inputs,
                                 const std::vector<config::Override>& planner_overrides) {
  if (!cmd.plan_dir.empty() && !isPlanned(sc))
    throw std::invalid_argument(
        "--plan: " + sc.source +
        " is not a planned maneuver (reference.type plan_drive or plan_step)");
  if (!isPlanned(sc)) return std::nullopt;
  std::optional<SavedPlan> plan;
  const std::string who = "walkex run: " + sc.name + ": ";
  if (!cmd.plan_dir.empty()) {
    plan = loadSavedPlan(cmd.plan_dir, w.model, w.start.q);
    for (const char* file : {"plan.json", "plan.csv"})
      inputs.addFile(file, (std::filesystem::path(cmd.plan_dir) / file).string());
    if (cmd.progress) std::cerr << who << "tracking the plan in " << cmd.plan_dir << "\n";
  } else {
    if (cmd.progress) std::cerr << who << "planning …\n";
    const PlannedManeuver m = planScenario(
        w.model, w.terrain, sc, w.start.q, 1.0 / sc.control_rate_hz, nullptr,
        cmd.progress ? progressPrinter(std::cerr, who + "planning: ") : plan::nlp::ProgressFn{},
        cmd.planner_config.empty() ? sc.planner_config_path : cmd.planner_config, {},
        planner_overrides);
    plan = SavedPlan{m.reference, planSummary(m), m.plan.report.success};
    inputs.add("planner", m.planner_config.source, m.planner_config);
  }
  if (std::abs(plan->reference.period() - 1.0 / sc.control_rate_hz) > 1e-9)
    throw std::invalid_argument(
        "--plan: " + cmd.plan_dir + ": sampled every " + std::to_string(plan->reference.period()) +
        " s, the scenario's control period is " + std::to_string(1.0 / sc.control_rate_hz) + " s");
  return plan;
}

/// run.json's verdict: an interruption (`stopped_by`, the signal; 0: none), the plan's
/// convergence, a fall, a reference that did not finish, non-finite metrics and the scenario's
/// pass limits.
void judge(const Scenario& sc, const std::optional<SavedPlan>& plan, double reference_end,
           const control::ReferenceClock& clock, int stopped_by, nlohmann::json& run) {
  nlohmann::json failures = nlohmann::json::array();
  if (stopped_by != 0) {  // SIGINT or SIGTERM: counted, and never a pass
    run["interrupted"] = true;
    run["signal"] = stopped_by == SIGINT    ? "SIGINT"
                    : stopped_by == SIGTERM ? "SIGTERM"
                                            : std::to_string(stopped_by);
    failures.push_back("interrupted by " + run["signal"].get<std::string>() + " at " +
                       std::to_string(sc.duration_s) + " s");
  }
  if (plan && !plan->converged)
    failures.push_back("plan: " + plan->summary.value("status", std::string("not converged")));
  if (run["metrics"]["tipped"].get<bool>())
    failures.push_back("fell: the machine tipped over (|roll| or |pitch| > 30°)");
  if (run["metrics"]["body_contact"].get<bool>())
    failures.push_back("fell: its body, cabin or shovel hit the ground");
  if (clock.holding() && !sc.accept_stall)
    failures.push_back(
        "stalled: the machine made no progress along the reference and was held at " +
        std::to_string(clock.holdStart()) + " s (controller.yaml's reference_pace)");
  if (!clock.holding() && !clock.finished() &&
      reference_end <= sc.duration_s + 1e-6)  // meant to finish in the run
    failures.push_back("the reference did not finish: paced, its clock reached " +
                       std::to_string(clock.time()) + " of " + std::to_string(reference_end) +
                       " s (a longer duration_s?)");
  failNonFiniteMetrics(run["metrics"], failures);
  nlohmann::json unchecked = nlohmann::json::array();
  applyPassLimits(sc.pass, run["metrics"], failures, unchecked);
  run["passed"] = failures.empty();
  if (!unchecked.empty()) run["unchecked"] = unchecked;
  run["failures"] = failures;
}

/// The reference clock's outcome: how far the paced plan fell behind the run's clock, whether it
/// got to its end or was held; then the status: fell, else stalled (the controlled hold), else
/// whether the reference got to its end.
void recordClock(const control::ReferenceClock& clock, double run_time, nlohmann::json& run) {
  run["metrics"]["reference_lag_s"] = run_time - clock.time();
  run["metrics"]["reference_finished"] = clock.finished();
  run["metrics"]["stalled"] = clock.holding();
  if (clock.holding()) run["metrics"]["stall_time_s"] = clock.holdStart();
  run["status"] = run["metrics"]["fell"].get<bool>() ? "fell"
                  : clock.holding()                  ? "stalled"
                  : clock.finished()                 ? "completed"
                                                     : "unfinished";
}

/// What ran: the command, scenario, overrides, controller, bus, seed, duration, estimator.
nlohmann::json runHeader(const RunCommand& cmd, const Scenario& sc, const std::string& controller,
                         const BusRig& bus, bool use_tsif) {
  nlohmann::json run;
  run["command"] = "run";
  run["scenario"] = sc.source;
  if (!cmd.set.empty()) run["overrides"] = cmd.set;
  run["controller"] = controller;
  bus.describe(run);
  run["seed"] = sc.seed;
  run["duration_s"] = sc.duration_s;
  run["control_rate_hz"] = sc.control_rate_hz;
  run["estimator"] = use_tsif ? "tsif (two-state information filter, docs/estimation.md)"
                              : "truth (twin-provided, delayed and noisy; see docs/wbc.md)";
  return run;
}

/// The twin's machine next to the nominal one: total mass and CoM at the nominal posture.
nlohmann::json twinSummary(const World& w) {
  nlohmann::json j;
  for (auto [key, m] : {std::pair{"nominal", &w.model}, std::pair{"twin", &w.twin_machine.model}}) {
    const twin::MassSummary s = twin::massSummary(*m);
    j[key] = {{"total_mass_kg", s.mass_kg}, {"com_m", {s.com_m.x(), s.com_m.y(), s.com_m.z()}}};
  }
  j["frame"] = "base, at the nominal posture";
  return j;
}

/// log.csv (unless --no-log) and can.log over a bus, written while the run went, put under
/// their names; run.json last: its presence says the run finished.
void writeOutputs(const std::string& dir, RunRecorder& rec, BusRig& bus,
                  const nlohmann::json& run) {
  rec.commitLog();
  bus.commitCanLog();
  writeAtomically((std::filesystem::path(dir) / "run.json").string(), run.dump(2) + "\n");
}

/// What each tick reads and records besides the loop.
struct TickParts {
  TwinStateSource& source;
  const control::TsifEstimator& tsif;
  RunRecorder& rec;
  const interface::Reference& reference;
};

/// The closed loop for the scenario's duration, or with `duration_s: auto` until the reference has
/// ended and settle_s more (at most three times the reference's length and settle_s, for a paced
/// plan that stalls). Returns the ticks it ran.
int runLoop(const RunCommand& cmd, const Scenario& sc, World& w, BusRig& bus, ClosedLoop& loop,
            const TickParts& p) {
  SensorFaultSchedule faults(sc.sensor_faults);
  FaultSchedule timed_faults(w.model, sc.faults, sc.source);
  const double rate = sc.control_rate_hz;
  const double length =
      sc.duration_auto ? 3.0 * p.reference.endTime() + sc.settle_s + 10.0 : sc.duration_s;
  const int ticks = static_cast<int>(std::lround(length * rate));
  int settle_left = -1;  // ticks still to run once the reference has ended (auto)
  for (int k = 0; k < ticks; ++k) {
    const double t = w.twin->time();
    bus.beforeTick(t);
    faults.apply(t, *w.twin, p.rec.estimatorMetrics());
    timed_faults.apply(t, *w.twin);
    loop.tick(t, t);
    bus.afterWrite();
    loop.advance();
    p.rec.add(t, loop, p.source, p.tsif, !p.reference.ended(loop.referencePoint().plan_t));
    if (cmd.own_out_dir && stopSignal() != 0) return k + 1;  // what ran is written
    if (cmd.progress && k > 0 && k % static_cast<int>(10 * rate) == 0)
      std::cerr << "walkex run: " << sc.name << ": " << t << " / "
                << (sc.duration_auto ? "auto" : std::to_string(sc.duration_s)) << " s\n";
    if (!sc.duration_auto) continue;
    if (settle_left < 0 && (loop.clock().finished() || loop.clock().holding()))
      settle_left = static_cast<int>(std::lround(sc.settle_s * rate));
    if (settle_left == 0) return k + 1;
    if (settle_left > 0) --settle_left;
  }
  return ticks;
}

}  // namespace

nlohmann::json runScenario(const RunCommand& cmd) {
  RunFiles files = loadRunFiles(cmd);
  std::optional<StagedOutputDir> staged;
  if (cmd.own_out_dir) {
    staged.emplace(cmd.out_dir, "run.json");
    installStopSignals();
  }
  Scenario& sc = files.scenario;
  const bool use_tsif = cmd.estimator == "tsif";
  if (!use_tsif && cmd.estimator != "truth")
    throw std::invalid_argument("--estimator: expected tsif or truth, got '" + cmd.estimator + "'");
  const std::unique_ptr<World> world = makeWorld(sc, sc.seed);
  World& w = *world;
  control::ControllerConfig& config = files.controller;
  // The controller is told the ground's soil (the map's; the unmapped patches it is not): its
  // friction pyramids at no more than that soil's tan φ, its shear limit without the cohesion.
  config.contact.friction_coefficient =
      std::min(config.contact.friction_coefficient, std::tan(w.terrain.soil.ground.friction_angle));
  RunInputs inputs = worldInputs(sc, w);
  inputs.add("sensors", w.sensors.source, w.sensors);
  inputs.add("controller", config.source, config);
  auto controller = control::makeController(files.controller_name, w.model, config);
  const std::optional<SavedPlan> plan = planFor(cmd, sc, w, inputs, files.planner);
  const auto reference0 = std::chrono::steady_clock::now();
  const interface::Reference reference =
      plan ? plan->reference
           : scriptedReference(w.model, sc, w.start.q, sc.start.yaw_deg * M_PI / 180.0);
  const double reference_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - reference0).count();
  const std::string dir = staged ? staged->path() : cmd.out_dir;
  std::filesystem::create_directories(dir);
  BusRig bus(cmd, w, dir);
  control::TruthEstimatorOptions eo;
  eo.seed = sc.seed + 1000;
  control::TruthEstimator truth(eo);
  control::TsifEstimator tsif(w.model, w.sensors);  // what sensors.yaml says, not the twin's
  TwinStateSource source(truth, use_tsif ? &tsif : nullptr);
  // The clock paces planned maneuvers and scripted drives alike: a path to follow. Stands and
  // posture sines are timed test signals (their base does not travel) and keep their own time.
  control::PaceConfig pace = config.reference_pace;
  using Type = ScenarioReference::Type;
  if (!plan && sc.reference.type != Type::kDriveStraight && sc.reference.type != Type::kDriveArc)
    pace.enabled = false;
  const double period = 1.0 / sc.control_rate_hz;
  ClosedLoop loop(w.model, bus.robot(), source, *controller, reference, pace, period,
                  w.twin->time());
  if (bus.overBus())  // the harness's truth, not the bus's
    loop.setAfterRead(
        [&w](interface::Measurement& m) { w.twin->simulation().state(m.true_q, m.true_u); });
  // The metrics are the truth's: the twin's machine (its CoM for the stability margin).
  RunRecorder rec(w.twin_machine.model, *w.twin, use_tsif, sc.sensor_faults,
                  cmd.write_log ? (std::filesystem::path(dir) / "log.csv").string() : "");
  const auto wall0 = std::chrono::steady_clock::now();
  const int ticks = runLoop(cmd, sc, w, bus, loop, {source, tsif, rec, reference});
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const int stopped_by = cmd.own_out_dir ? stopSignal() : 0;
  if (sc.duration_auto || stopped_by) sc.duration_s = ticks * period;  // what ran

  nlohmann::json run = runHeader(cmd, sc, controller->name(), bus, use_tsif);
  run["metrics"] = rec.metrics().finish(w.twin->simulation().crashed(), sc.duration_s, wall);
  recordClock(loop.clock(), w.twin->time(), run);
  // Timing: the standing start's settling, and building the scripted reference (a plan's solve
  // is plan.solve_time_s).
  run["metrics"]["settle_wall_s"] = w.start.wall_s;
  run["metrics"]["reference_wall_s"] = plan ? 0.0 : reference_wall;
  if (plan) run["plan"] = plan->summary;
  if (use_tsif) rec.estimatorMetrics().finish(run["metrics"]);
  judge(sc, plan, reference.endTime(), loop.clock(), stopped_by, run);
  if (!sc.twin.empty()) run["twin"] = twinSummary(w);
  run["configuration"] = inputs.json();
  run["provenance"] = provenance();

  writeOutputs(dir, rec, bus, run);
  if (staged) staged->commit();
  return run;
}
std::string runCommandSummary(const RunCommand& cmd, bool& passed) {
  const nlohmann::json run = runScenario(cmd);
  passed = run["passed"].get<bool>();
  const auto& m = run["metrics"];
  std::ostringstream os;
  os << run["scenario"].get<std::string>() << " with " << run["controller"].get<std::string>()
     << ": " << (passed ? "PASSED" : "FAILED") << "\n";
  char line[256];
  std::snprintf(line, sizeof line,
                "  roll max %.2f°, pitch max %.2f°, height err RMS %.3f m, xy err RMS %.3f m, "
                "attitude err max %.2f°\n"
                "  tick median %.3f ms, p99 %.3f ms, max %.3f ms; %.1f× real time\n",
                m["base_roll_max_deg"].get<double>(), m["base_pitch_max_deg"].get<double>(),
                m["base_height_err_rms_m"].get<double>(), m["base_xy_err_rms_m"].get<double>(),
                m["base_attitude_err_max_deg"].get<double>(),
                m["controller_tick_ms_median"].get<double>(),
                m["controller_tick_ms_p99"].get<double>(),
                m["controller_tick_ms_max"].get<double>(), m["realtime_factor"].get<double>());
  os << line;
  for (const auto& f : run["failures"]) os << "  failure: " << f.get<std::string>() << "\n";
  os << "  → " << cmd.out_dir << "/\n";
  return os.str();
}

int runAndReport(const RunCommand& cmd, std::ostream& out) {
  bool passed = false;
  out << runCommandSummary(cmd, passed);
  if (const int sig = cmd.own_out_dir ? stopSignal() : 0) return 128 + sig;
  return passed ? 0 : 3;
}

std::string runDemo(const std::string& out_dir, bool* wbc_passed) {
  std::ostringstream os;
  os << "walkex demo: drive_over_bump — 8 m at 0.5 m/s, flat-ground reference, an unmapped 0.15 m "
        "bump under "
        "the LF wheel\n";
  const char* keys[] = {"base_roll_max_deg",         "base_pitch_max_deg",
                        "base_attitude_err_max_deg", "base_height_err_rms_m",
                        "base_xy_err_rms_m",         "lf_hfe_range_rad",
                        "stability_margin_min_m",    "controller_tick_ms_median",
                        "controller_tick_ms_max",    "realtime_factor"};
  nlohmann::json runs[2];
  const char* controllers[2] = {"wbc", "joint-pd"};
  for (int k = 0; k < 2; ++k) {
    RunCommand cmd;
    cmd.scenario_path = model::assetPath("scenarios/drive_over_bump.yaml");
    cmd.controller = controllers[k];
    cmd.out_dir = (std::filesystem::path(out_dir) / controllers[k]).string();
    std::cerr << "walkex demo: running drive_over_bump with " << controllers[k] << " …\n";
    runs[k] = runScenario(cmd);
  }
  char line[200];
  std::snprintf(line, sizeof line, "  %-28s %12s %12s\n", "metric", "wbc", "joint-pd");
  os << line;
  for (const char* key : keys) {
    std::snprintf(line, sizeof line, "  %-28s %12.4f %12.4f\n", key,
                  runs[0]["metrics"][key].get<double>(), runs[1]["metrics"][key].get<double>());
    os << line;
  }
  for (int k = 0; k < 2; ++k) {
    std::snprintf(line, sizeof line, "  %-28s %12s\n",
                  (std::string("passed (") + controllers[k] + ")").c_str(),
                  runs[k]["passed"].get<bool>() ? "yes" : "no");
    os << line;
  }
  os << "  logs → " << out_dir << "/{wbc,joint-pd}/\n";
  if (wbc_passed) *wbc_passed = runs[0]["passed"].get<bool>();
  for (const char* c : controllers) {
    ReportCommand rc;
    rc.dir = (std::filesystem::path(out_dir) / c).string();
    rc.progress = false;
    std::cerr << "walkex demo: writing the report of the " << c << " run …\n";
    os << "  report → " << runReportCommand(rc) << "\n";
  }
  return os.str();
}

}  // namespace walkex::harness
