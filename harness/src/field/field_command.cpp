#include "walkex/harness/field_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "../output.hpp"
#include "field_logger.hpp"
#include "walkex/can/can_interface.hpp"
#include "walkex/control/controller.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
#include "walkex/harness/bus_spec.hpp"
#include "walkex/harness/frame_tap.hpp"
#include "walkex/harness/realtime.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/stop_signals.hpp"
#include "walkex/model/load.hpp"
#include "walkex/model/sensor_config.hpp"
#include "walkex/plan/plan_file.hpp"

namespace walkex::harness {
namespace {

namespace fs = std::filesystem;

constexpr std::array<bool, interface::kLegs> kAllStance{true, true, true, true};

/// A scenario file, or a name in assets/scenarios.
std::string resolveManeuver(const std::string& name) {
  if (fs::exists(name)) return name;
  const std::string asset = model::assetPath("scenarios/" + name + ".yaml");
  if (fs::exists(asset)) return asset;
  throw std::invalid_argument("--maneuver: '" + name +
                              "' is neither a scenario file nor a name in " +
                              model::assetPath("scenarios") + " (e.g. drive_over_bump)");
}

/// Where the machine stands: the estimate's base pose, the encoders' joints (0 without one:
/// the wheels, whose angle nothing reads).
Eigen::VectorXd measuredConfiguration(const model::Model& model,
                                      const interface::EstimatedState& est,
                                      const interface::Measurement& m) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q.head<3>() = est.position;
  q.segment<4>(3) = est.orientation.coeffs();  // x y z w, the model's layout
  for (const model::Joint& j : model.joints()) {
    const double v = m.joint_position[j.index];
    q[j.q_index] = std::isfinite(v) ? v : 0.0;
  }
  return q;
}

nlohmann::json preflightJson(const std::vector<PreflightCheck>& checks) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : checks) a.push_back({{"check", c.name}, {"go", c.go}, {"detail", c.detail}});
  return a;
}

/// Reads the bus and feeds the estimator (standing) for `seconds` at the control period; sends
/// nothing. False when a stop signal came.
bool listen(can::CanInterface& bus, control::TsifEstimator& tsif, interface::Measurement& m,
            double period, double seconds, const interface::EstimatedState*& est) {
  const double start = monotonicNow();
  const PeriodicDeadlines clock(start, period);
  const long n = std::max(1L, std::lround(seconds / period));
  for (long k = 1; k <= n; ++k) {
    clock.waitFor(k);
    if (stopSignal() != 0) return false;
    bus.read(m);
    const interface::EstimatedState& e = tsif.update(m, kAllStance, monotonicNow());
    est = tsif.initialised() && e.valid ? &e : nullptr;
  }
  return true;
}

/// The start of the loop's first period: just after the ECUs' feedback arrives, so each tick
/// works on the freshest feedback (the ECUs send on their own clock, every control period).
double alignedStart(const can::CanInterface& bus, double period) {
  const auto& msgs = bus.messageSet().messages();
  double newest = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < msgs.size(); ++k)
    if (msgs[k].kind == can::MessageKind::kJointFeedback) newest = std::min(newest, bus.age(k));
  const double now = monotonicNow();
  if (!std::isfinite(newest)) return now + 0.01;
  const double arrival = now - newest + 0.001;  // its frames are through within a millisecond
  return arrival + std::ceil((now + 0.005 - arrival) / period) * period;
}

}  // namespace

int fieldExitCode(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
    case StopReason::kPlanEnd:
      return kFieldPlanEnd;
    case StopReason::kOperatorStop:
      return kFieldOperatorStop;
    case StopReason::kEstop:
      return kFieldEstop;
    case StopReason::kEstimatorFailure:
      return kFieldEstimatorFailure;
    case StopReason::kWatchdog:
      return kFieldLinkLost;
  }
  return kFieldError;
}

FieldOutcome runField(const FieldCommand& cmd) {
  // Everything that can be wrong with the inputs is found before the bus is opened.
  if (cmd.plan_dir.empty() == cmd.maneuver.empty())
    throw std::invalid_argument("expected exactly one of --plan DIR and --maneuver NAME");
  if (!(cmd.preflight_s >= 0.5))
    throw std::invalid_argument(
        "--preflight: expected at least 0.5 s (the estimator aligns while standing)");
  if (!(cmd.stop_hold_s >= 0.0)) throw std::invalid_argument("--stop-hold: expected ≥ 0 s");
  const BusSpec spec = parseBusSpec(cmd.bus);
  const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  const model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  const model::SensorConfig sensors = model::loadSensorConfig(model::defaultSensorPath());
  const control::ControllerConfig config =
      control::loadControllerConfig(control::defaultControllerPath());
  std::optional<Scenario> scenario;
  interface::Reference reference;
  std::string maneuver_name;
  if (!cmd.plan_dir.empty()) {
    const fs::path csv = fs::path(cmd.plan_dir) / "plan.csv";
    if (!fs::exists(csv))
      throw std::invalid_argument("--plan: " + csv.string() +
                                  " not found (write one with `walkex plan`)");
    reference = plan::readPlanCsv(csv.string(), model);
    maneuver_name = "plan " + cmd.plan_dir;
  } else {
    scenario = loadScenario(resolveManeuver(cmd.maneuver));
    if (scenario->reference.planned())
      throw std::invalid_argument(
          "--maneuver: " + scenario->source +
          " is a planned maneuver: plan it with `walkex plan`, then --plan DIR");
    maneuver_name = scenario->name;
  }
  const double period = scenario ? 1.0 / scenario->control_rate_hz : reference.period();
  auto controller = control::makeController("wbc", model, config);

  fs::create_directories(cmd.out_dir);
  const auto out = [&](const char* name) { return (fs::path(cmd.out_dir) / name).string(); };
  std::unique_ptr<can::Transport> transport = openBus(spec, BusSide::kController);
  SpscRing<LogRow> rows(4096);           // 40 s at 100 Hz
  SpscRing<can::Frame> frames(1 << 16);  // ≈ 9 s of both directions
  FrameTap tap(*transport, frames, !cmd.dry_run);
  can::CanInterfaceOptions bo;
  bo.control_period_s = period;
  bo.sample_age_s = sensors.joints.latency_s;
  bo.gnss_period_s = 1.0 / sensors.gnss.rate_hz;
  can::CanInterface bus(
      model, tap, [](double) {}, bo);  // the world's time passes on its own
  control::TsifEstimator tsif(model, sensors);
  interface::Measurement m(model);
  installStopSignals();
  const auto say = [&](const std::string& s) {
    if (cmd.progress) std::cerr << "walkex field: " << s << "\n";
  };

  nlohmann::json run;
  run["command"] = "field";
  run["bus"] = cmd.bus;
  run["maneuver"] = maneuver_name;
  run["dry_run"] = cmd.dry_run;
  run["control_rate_hz"] = 1.0 / period;
  const auto finishEarly = [&](int code, const std::string& reason, const char* stop) {
    run["exit_code"] = code;
    run["stop_reason"] = stop;
    run["reason"] = reason;
    run["moved"] = false;
    writeAtomically(out("run.json"), run.dump(2) + "\n");
    return FieldOutcome{code, reason};
  };

  // 1. Listen: nothing is sent, so the machine stays in its safe state.
  say("listening to " + cmd.bus + " for " + std::to_string(cmd.preflight_s).substr(0, 4) +
      " s (nothing sent) …");
  const interface::EstimatedState* est = nullptr;
  const std::array<double, 2> bits0{bus.receivedBits(0), bus.receivedBits(1)};
  const double listen_start = monotonicNow();
  if (!listen(bus, tsif, m, period, cmd.preflight_s, est))
    return finishEarly(kFieldOperatorStop, "stopped by a signal during pre-flight",
                       "operator_stop");

  // 2. The reference, and the checks on the bus as it is now (building a long reference takes a
  // while: the signals' ages are judged on a read after it).
  if (scenario && est)
    reference = scriptedReference(model, *scenario, measuredConfiguration(model, *est, m));
  if (!listen(bus, tsif, m, period, 2 * period, est))
    return finishEarly(kFieldOperatorStop, "stopped by a signal during pre-flight",
                       "operator_stop");
  PreflightInput in;
  in.model = &model;
  in.bus = &bus;
  in.measurement = &m;
  in.estimate = est;
  in.reference = &reference;
  in.sensors = &sensors;
  in.control_period_s = period;
  in.window_s = monotonicNow() - listen_start;
  in.bits_before = bits0;
  std::vector<PreflightCheck> checks = preflightChecks(in, cmd.limits);
  std::cout << preflightTable(checks) << std::flush;
  run["preflight"] = preflightJson(checks);
  if (!allGo(checks)) return finishEarly(kFieldNoGo, "NO-GO: " + firstNoGo(checks), "no_go");

  // 3. The operator's confirmation; then the bus once more, as it is now.
  if (!cmd.yes) {
    std::cout << "start " << maneuver_name << (cmd.dry_run ? " (dry run)" : "") << " on " << cmd.bus
              << "? type 'yes' to go: " << std::flush;
    std::string answer;
    const bool answered = static_cast<bool>(std::getline(std::cin, answer));
    if (stopSignal() != 0)
      return finishEarly(kFieldOperatorStop, "stopped by a signal at the prompt", "operator_stop");
    if (!answered || (answer != "yes" && answer != "y"))
      return finishEarly(kFieldDeclined, "declined by the operator", "declined");
    in.bits_before = {bus.receivedBits(0), bus.receivedBits(1)};
    in.window_s = 0.5;
    if (!listen(bus, tsif, m, period, in.window_s, est))
      return finishEarly(kFieldOperatorStop, "stopped by a signal before the start",
                         "operator_stop");
    in.estimate = est;
    checks = preflightChecks(in, cmd.limits);
    run["preflight_after_confirmation"] = preflightJson(checks);
    if (!allGo(checks))
      return finishEarly(kFieldNoGo, "NO-GO after confirmation: " + firstNoGo(checks), "no_go");
  }
  plan::writePlanCsv(out("reference.csv"), model, reference);

  // 4. The loop.
  // A plan (--plan) is played on the reference clock, as in `walkex run`; a scripted maneuver
  // keeps its own time. Paced, a plan can take up to 1 / min_pace of its own (docs/plan.md).
  FieldLoopOptions loop_options;
  loop_options.pace = config.reference_pace;
  loop_options.period_s = period;
  if (cmd.plan_dir.empty()) loop_options.pace.enabled = false;
  const double slowest = loop_options.pace.enabled ? loop_options.pace.min_pace : 1.0;
  const long plan_ticks =
      std::lround((reference.endTime() - reference.startTime()) / period / slowest) + 1;
  const long hold_ticks = std::lround(cmd.stop_hold_s / period);
  std::vector<double> late, work;  // per tick, s; sized now so that the loop never allocates
  late.reserve(static_cast<size_t>(plan_ticks + hold_ticks + 1));
  work.reserve(late.capacity());
  std::vector<double> controller_us, estimator_us;
  controller_us.reserve(late.capacity());
  estimator_us.reserve(late.capacity());
  FieldLoop loop(model, bus, tsif, *controller, reference, rows, loop_options);
  FieldLogger logger(out("log.csv"), out("can.log"), FieldLoop::columns(model), rows, frames,
                     cmd.progress, reference.endTime());
  run["running"] = true;
  writeAtomically(out("run.json"), run.dump(2) + "\n");  // a killed run leaves this much
  const RealtimeStatus rt = enterRealtime(cmd.priority);
  if (!rt.warning.empty()) say("warning: " + rt.warning);
  say(std::string(cmd.dry_run ? "dry run: " : "") + "running " + maneuver_name + " (" +
      std::to_string(plan_ticks) + " ticks) …");
  const double start = alignedStart(bus, period);
  const PeriodicDeadlines clock(start, period, cmd.spin_s);
  long misses = 0, k = 0;
  StopReason reason = StopReason::kNone;
  const auto record = [&](double l, double w0, long tick) {
    const double w1 = monotonicNow();
    if (late.size() < late.capacity()) {
      late.push_back(l);
      work.push_back(w1 - w0);
    }
    if (w1 > clock.deadline(tick + 1)) ++misses;  // its work ran into the next period
  };
  for (; k < plan_ticks && reason == StopReason::kNone; ++k) {
    const double l = clock.waitFor(k);
    const double w0 = monotonicNow();
    reason = loop.tick(reference.startTime() + static_cast<double>(k) * period, w0, l,
                       stopSignal() != 0);
    record(l, w0, k);
    if (controller_us.size() < controller_us.capacity()) {
      controller_us.push_back(loop.controllerUs());
      estimator_us.push_back(loop.estimatorUs());
    }
  }
  if (reason == StopReason::kNone) reason = StopReason::kPlanEnd;
  const double stopped_at = reference.startTime() + static_cast<double>(k - 1) * period;
  // 5. The controlled stop.
  for (long h = 0; h < hold_ticks; ++h, ++k) {
    const double l = clock.waitFor(k);
    const double w0 = monotonicNow();
    loop.holdTick(stopped_at, w0, l);
    record(l, w0, k);
  }
  logger.finish();

  const int code = fieldExitCode(reason);
  run.erase("running");
  run["exit_code"] = code;
  run["stop_reason"] = toString(reason);
  run["stopped_at_s"] = stopped_at;
  run["moved"] = !cmd.dry_run;
  run["ticks"] = k;
  run["timing"] = {
      {"tick_lateness_ms_p50", 1e3 * percentile(late, 0.5)},
      {"tick_lateness_ms_p99", 1e3 * percentile(late, 0.99)},
      {"tick_lateness_ms_max", 1e3 * percentile(late, 1.0)},
      {"tick_work_ms_median", 1e3 * percentile(work, 0.5)},
      {"tick_work_ms_p99", 1e3 * percentile(work, 0.99)},
      {"tick_work_ms_max", 1e3 * percentile(work, 1.0)},
      {"deadline_misses", misses},
      {"deadline_miss_ratio", k > 0 ? static_cast<double>(misses) / static_cast<double>(k) : 0.0},
      {"controller_tick_us_median", percentile(controller_us, 0.5)},
      {"controller_tick_us_p99", percentile(controller_us, 0.99)},
      {"estimator_tick_us_median", percentile(estimator_us, 0.5)},
  };
  run["realtime"] = {{"memory_locked", rt.memory_locked},
                     {"sched_fifo", rt.fifo},
                     {"priority", rt.priority},
                     {"warning", rt.warning}};
  run["log"] = {{"rows", logger.rowsWritten()},
                {"rows_dropped", rows.dropped()},
                {"can_frames", logger.framesWritten()},
                {"can_frames_dropped", frames.dropped()}};
  run["link"] = {{"final", can::toString(bus.link())}, {"missed_cycles", bus.missedCycles()}};
  std::string why =
      std::string(toString(reason)) + " at " + std::to_string(stopped_at).substr(0, 6) + " s";
  run["reason"] = why;
  writeAtomically(out("run.json"), run.dump(2) + "\n");
  char line[200];
  std::snprintf(line, sizeof line,
                "%s; tick lateness p99 %.3f ms, max %.3f ms; %ld deadline misses in %ld ticks",
                why.c_str(), 1e3 * percentile(late, 0.99), 1e3 * percentile(late, 1.0), misses, k);
  say(std::string(line) + " → " + cmd.out_dir + "/");
  return FieldOutcome{code, why};
}

}  // namespace walkex::harness
