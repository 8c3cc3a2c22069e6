#include "walkex/harness/field_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "../output.hpp"
#include "field_logger.hpp"
#include "walkex/can/can_interface.hpp"
#include "walkex/can/candump_log.hpp"
#include "walkex/control/controller.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
#include "walkex/harness/bus_spec.hpp"
#include "walkex/harness/duration_histogram.hpp"
#include "walkex/harness/frame_tap.hpp"
#include "walkex/harness/plan_command.hpp"
#include "walkex/harness/provenance.hpp"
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

namespace {

void checkOptions(const FieldCommand& cmd) {
  if (cmd.plan_dir.empty() == cmd.maneuver.empty())
    throw std::invalid_argument("expected exactly one of --plan DIR and --maneuver NAME");
  if (!(cmd.preflight_s >= 0.5))
    throw std::invalid_argument(
        "--preflight: expected at least 0.5 s (the estimator aligns while standing)");
  if (!(cmd.stop_hold_s >= 0.0)) throw std::invalid_argument("--stop-hold: expected ≥ 0 s");
}

/// What `walkex field` runs, all read and checked before the bus is opened: the machine's files
/// and the maneuver (a saved plan, or a scripted scenario whose reference is built later, from
/// where the machine stands).
struct FieldInputs {
  explicit FieldInputs(const FieldCommand& cmd)
      : spec((checkOptions(cmd), parseBusSpec(cmd.bus))),
        machine(model::loadMachineConfig(model::defaultMachinePath())),
        model(model::loadModel(model::defaultUrdfPath(), machine)),
        sensors(model::loadSensorConfig(model::defaultSensorPath())),
        config(control::loadControllerConfig(control::defaultControllerPath())) {
    if (!cmd.plan_dir.empty()) {
      const fs::path csv = fs::path(cmd.plan_dir) / "plan.csv";
      if (!fs::exists(csv))
        throw std::invalid_argument("--plan: " + csv.string() +
                                    " not found (write one with `walkex plan`)");
      // A plan that fails its checks is the pre-flight's no-go (its "plan valid" row names the
      // file, row and field), not an error before the bus: the operator sees it among the rest.
      try {
        reference = fs::exists(fs::path(cmd.plan_dir) / "plan.json")
                        ? readSavedPlan(cmd.plan_dir, model).reference
                        : plan::readPlanCsv(csv.string(), model);
        char what[160];
        std::snprintf(what, sizeof what,
                      "%ld rows, %.2f s: every row finite, its times uniform, quaternions unit, "
                      "joints within limits",
                      reference.sampleCount(), reference.endTime() - reference.startTime());
        plan_summary = what;
      } catch (const std::exception& e) {
        plan_error = e.what();
      }
      maneuver_name = "plan " + cmd.plan_dir;
    } else {
      scenario = loadScenario(resolveScenario(cmd.maneuver, "--maneuver"));
      if (scenario->reference.planned())
        throw std::invalid_argument(
            "--maneuver: " + scenario->source +
            " is a planned maneuver: plan it with `walkex plan`, then --plan DIR");
      maneuver_name = scenario->name;
    }
    period = scenario             ? 1.0 / scenario->control_rate_hz
             : plan_error.empty() ? reference.period()
                                  : period;
  }
  BusSpec spec;
  model::MachineConfig machine;
  model::Model model;
  model::SensorConfig sensors;
  control::ControllerConfig config;
  std::optional<Scenario> scenario;
  interface::Reference reference;
  std::string maneuver_name;
  std::string plan_error;    ///< why a --plan failed its checks (the pre-flight's no-go)
  std::string plan_summary;  ///< what a valid --plan is
  double period = 0.01;
};

can::CanInterfaceOptions busOptions(const FieldInputs& in) {
  can::CanInterfaceOptions bo;
  bo.control_period_s = in.period;
  bo.sample_age_s = in.sensors.joints.latency_s;
  bo.gnss_period_s = 1.0 / in.sensors.gnss.rate_hz;
  return bo;
}

/// Each tick's figures, in constant memory (a field run may last hours) that never allocates.
struct TickTimes {
  DurationHistogram late, work;  ///< s: how late each tick woke, how long its work took
  DurationHistogram controller_us, estimator_us;
  long misses = 0;  ///< ticks whose work ran into the next period
  nlohmann::json json(long ticks) const {
    return {
        {"tick_lateness_ms_p50", 1e3 * late.percentile(0.5)},
        {"tick_lateness_ms_p99", 1e3 * late.percentile(0.99)},
        {"tick_lateness_ms_max", 1e3 * late.max()},
        {"tick_work_ms_median", 1e3 * work.percentile(0.5)},
        {"tick_work_ms_p99", 1e3 * work.percentile(0.99)},
        {"tick_work_ms_max", 1e3 * work.max()},
        {"deadline_misses", misses},
        {"deadline_miss_ratio",
         ticks > 0 ? static_cast<double>(misses) / static_cast<double>(ticks) : 0.0},
        {"controller_tick_us_median", controller_us.percentile(0.5)},
        {"controller_tick_us_p99", controller_us.percentile(0.99)},
        {"estimator_tick_us_median", estimator_us.percentile(0.5)},
    };
  }
};

/// One `walkex field` run on an open bus: listen, pre-flight, the operator's go, the loop, the
/// controlled stop; run.json written at each of them (a killed run leaves what it reached).
class FieldRun {
 public:
  FieldRun(const FieldCommand& cmd, FieldInputs& in)
      : cmd_(cmd),
        in_(in),
        transport_(openBus(in.spec, BusSide::kController)),
        tap_(*transport_, frames_, !cmd.dry_run),
        bus_(
            in.model, tap_, [](double) {}, busOptions(in)),  // the world's time passes alone
        tsif_(in.model, in.sensors),
        m_(in.model),
        controller_(control::makeController("wbc", in.model, in.config)) {
    installStopSignals();
    run_["command"] = "field";
    run_["provenance"] = provenance();
    run_["bus"] = cmd.bus;
    run_["maneuver"] = in.maneuver_name;
    run_["dry_run"] = cmd.dry_run;
    run_["control_rate_hz"] = 1.0 / in.period;
  }

  FieldOutcome run() {
    if (std::optional<FieldOutcome> early = preflight()) return *early;
    plan::writePlanCsv(out("reference.csv"), in_.model, in_.reference);
    return loopAndStop();
  }

 private:
  std::string out(const char* name) const { return (fs::path(cmd_.out_dir) / name).string(); }
  void say(const std::string& s) const {
    if (cmd_.progress) std::cerr << "walkex field: " << s << "\n";
  }
  FieldOutcome finishEarly(int code, const std::string& reason, const char* stop) {
    run_["exit_code"] = code;
    run_["stop_reason"] = stop;
    run_["reason"] = reason;
    run_["moved"] = false;
    writeAtomically(out("run.json"), run_.dump(2) + "\n");
    return FieldOutcome{code, reason};
  }
  bool listenFor(double seconds) { return listen(bus_, tsif_, m_, in_.period, seconds, est_); }

  /// Steps 1–3: listen, check, ask. An outcome when the run ends before the machine moves.
  std::optional<FieldOutcome> preflight() {
    // 1. Listen: nothing is sent, so the machine stays in its safe state.
    say("listening to " + cmd_.bus + " for " + std::to_string(cmd_.preflight_s).substr(0, 4) +
        " s (nothing sent) …");
    const std::array<double, 2> bits0{bus_.receivedBits(0), bus_.receivedBits(1)};
    const double listen_start = monotonicNow();
    const auto signalled = [&](const char* when) {
      return finishEarly(kFieldOperatorStop, std::string("stopped by a signal ") + when,
                         "operator_stop");
    };
    if (!listenFor(cmd_.preflight_s)) return signalled("during pre-flight");
    // 2. The reference, and the checks on the bus as it is now (building a long reference takes
    // a while: the signals' ages are judged on a read after it).
    if (in_.scenario && est_)
      in_.reference =
          scriptedReference(in_.model, *in_.scenario, measuredConfiguration(in_.model, *est_, m_));
    if (!listenFor(2 * in_.period)) return signalled("during pre-flight");
    PreflightInput in;
    in.model = &in_.model;
    in.bus = &bus_;
    in.measurement = &m_;
    in.estimate = est_;
    in.reference = &in_.reference;
    in.plan_error = in_.plan_error.empty() ? nullptr : &in_.plan_error;
    in.plan_summary = in_.scenario ? "scripted maneuver " + in_.maneuver_name : in_.plan_summary;
    in.sensors = &in_.sensors;
    in.control_period_s = in_.period;
    in.window_s = monotonicNow() - listen_start;
    in.bits_before = bits0;
    std::vector<PreflightCheck> checks = preflightChecks(in, cmd_.limits);
    std::cout << preflightTable(checks) << std::flush;
    run_["preflight"] = preflightJson(checks);
    if (!allGo(checks)) return finishEarly(kFieldNoGo, "NO-GO: " + firstNoGo(checks), "no_go");
    if (cmd_.yes) return std::nullopt;
    // 3. The operator's confirmation; then the bus once more, as it is now.
    std::cout << "start " << in_.maneuver_name << (cmd_.dry_run ? " (dry run)" : "") << " on "
              << cmd_.bus << "? type 'yes' to go: " << std::flush;
    std::string answer;
    const bool answered = static_cast<bool>(std::getline(std::cin, answer));
    if (stopSignal() != 0) return signalled("at the prompt");
    if (!answered || (answer != "yes" && answer != "y"))
      return finishEarly(kFieldDeclined, "declined by the operator", "declined");
    in.bits_before = {bus_.receivedBits(0), bus_.receivedBits(1)};
    in.window_s = 0.5;
    if (!listenFor(in.window_s)) return signalled("before the start");
    in.estimate = est_;
    checks = preflightChecks(in, cmd_.limits);
    run_["preflight_after_confirmation"] = preflightJson(checks);
    if (!allGo(checks))
      return finishEarly(kFieldNoGo, "NO-GO after confirmation: " + firstNoGo(checks), "no_go");
    return std::nullopt;
  }

  /// Steps 4–5: the loop at the control rate, then the controlled stop; run.json's result.
  FieldOutcome loopAndStop() {
    // A plan (--plan) is played on the reference clock, as in `walkex run`; a scripted maneuver
    // keeps its own time. Paced, a plan can take up to 1 / min_pace of its own
    // (docs/plan-decisions.md).
    FieldLoopOptions loop_options;
    loop_options.pace = in_.config.reference_pace;
    loop_options.period_s = in_.period;
    if (cmd_.plan_dir.empty()) loop_options.pace.enabled = false;
    const double period = in_.period;
    const interface::Reference& reference = in_.reference;
    const double slowest = loop_options.pace.enabled ? loop_options.pace.min_pace : 1.0;
    const long plan_ticks =
        std::lround((reference.endTime() - reference.startTime()) / period / slowest) + 1;
    const long hold_ticks = std::lround(cmd_.stop_hold_s / period);
    const auto times_storage = std::make_unique<TickTimes>();  // 220 kB: not on the stack
    TickTimes& times = *times_storage;
    FieldLoop loop(in_.model, bus_, tsif_, *controller_, reference, rows_, loop_options);
    FieldLogger logger(out("log.csv"), out("can.log"), FieldLoop::columns(in_.model), rows_,
                       frames_, cmd_.progress, reference.endTime(),
                       can::epochOffset(transport_->now()));
    run_["running"] = true;
    writeAtomically(out("run.json"), run_.dump(2) + "\n");  // a killed run leaves this much
    const RealtimeStatus rt = enterRealtime(cmd_.priority);
    if (!rt.warning.empty()) say("warning: " + rt.warning);
    say(std::string(cmd_.dry_run ? "dry run: " : "") + "running " + in_.maneuver_name + " (" +
        std::to_string(plan_ticks) + " ticks) …");
    const PeriodicDeadlines clock(alignedStart(bus_, period), period, cmd_.spin_s);
    long k = 0;
    StopReason reason = StopReason::kNone;
    const auto record = [&](double l, double w0, long tick) {
      const double w1 = monotonicNow();
      times.late.add(l);
      times.work.add(w1 - w0);
      if (w1 > clock.deadline(tick + 1)) ++times.misses;  // its work ran into the next period
    };
    for (; k < plan_ticks && reason == StopReason::kNone; ++k) {
      const double l = clock.waitFor(k);
      const double w0 = monotonicNow();
      reason = loop.tick(reference.startTime() + static_cast<double>(k) * period, w0, l,
                         stopSignal() != 0);
      record(l, w0, k);
      times.controller_us.add(loop.controllerUs());
      times.estimator_us.add(loop.estimatorUs());
    }
    if (reason == StopReason::kNone) reason = StopReason::kPlanEnd;
    const double stopped_at = reference.startTime() + static_cast<double>(k - 1) * period;
    for (long h = 0; h < hold_ticks; ++h, ++k) {  // the controlled stop
      const double l = clock.waitFor(k);
      const double w0 = monotonicNow();
      loop.holdTick(stopped_at, w0, l);
      record(l, w0, k);
    }
    logger.finish();
    return finish(reason, stopped_at, k, times, rt, logger);
  }

  FieldOutcome finish(StopReason reason, double stopped_at, long ticks, const TickTimes& times,
                      const RealtimeStatus& rt, const FieldLogger& logger) {
    const int code = fieldExitCode(reason);
    run_.erase("running");
    run_["exit_code"] = code;
    run_["stop_reason"] = toString(reason);
    run_["stopped_at_s"] = stopped_at;
    run_["moved"] = !cmd_.dry_run;
    run_["ticks"] = ticks;
    run_["timing"] = times.json(ticks);
    run_["realtime"] = {{"memory_locked", rt.memory_locked},
                        {"sched_fifo", rt.fifo},
                        {"priority", rt.priority},
                        {"warning", rt.warning}};
    run_["log"] = {{"rows", logger.rowsWritten()},
                   {"rows_dropped", rows_.dropped()},
                   {"can_frames", logger.framesWritten()},
                   {"can_frames_dropped", frames_.dropped()}};
    run_["link"] = {{"final", can::toString(bus_.link())}, {"missed_cycles", bus_.missedCycles()}};
    const std::string why =
        std::string(toString(reason)) + " at " + std::to_string(stopped_at).substr(0, 6) + " s";
    run_["reason"] = why;
    writeAtomically(out("run.json"), run_.dump(2) + "\n");
    char line[200];
    std::snprintf(line, sizeof line,
                  "%s; tick lateness p99 %.3f ms, max %.3f ms; %ld deadline misses in %ld ticks",
                  why.c_str(), 1e3 * times.late.percentile(0.99), 1e3 * times.late.max(),
                  times.misses, ticks);
    say(std::string(line) + " → " + cmd_.out_dir + "/");
    return FieldOutcome{code, why};
  }

  const FieldCommand& cmd_;
  FieldInputs& in_;
  std::unique_ptr<can::Transport> transport_;
  SpscRing<LogRow> rows_{4096};           // 40 s at 100 Hz
  SpscRing<can::Frame> frames_{1 << 16};  // ≈ 9 s of both directions
  FrameTap tap_;
  can::CanInterface bus_;
  control::TsifEstimator tsif_;
  interface::Measurement m_;
  std::unique_ptr<control::Controller> controller_;
  const interface::EstimatedState* est_ = nullptr;
  nlohmann::json run_;
};

}  // namespace

FieldOutcome runField(const FieldCommand& cmd) {
  // Everything that can be wrong with the inputs is found before the bus is opened.
  FieldInputs in(cmd);
  fs::create_directories(cmd.out_dir);
  FieldRun run(cmd, in);
  return run.run();
}

}  // namespace walkex::harness
