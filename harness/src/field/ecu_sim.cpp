#include "walkex/harness/ecu_sim_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../output.hpp"
#include "walkex/can/ecu_emulator.hpp"
#include "walkex/harness/bus_spec.hpp"
#include "walkex/harness/realtime.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/stop_signals.hpp"
#include "walkex/harness/world.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness {
namespace {

const char* stateName(can::EcuState s) {
  switch (s) {
    case can::EcuState::kOperational:
      return "operational";
    case can::EcuState::kDegraded:
      return "degraded";
    case can::EcuState::kSafeStop:
      return "safe_state";
  }
  return "?";
}

/// The machine with a miscalibrated encoder: what the field runner's range check must catch.
class EncoderOffset final : public interface::RobotInterface {
 public:
  EncoderOffset(interface::RobotInterface& inner, int joint, double offset)
      : inner_(inner), joint_(joint), offset_(offset) {}
  const model::Model& model() const override { return inner_.model(); }
  void read(interface::Measurement& out) override {
    inner_.read(out);
    if (joint_ >= 0) out.joint_position[joint_] += offset_;
  }
  void write(const interface::Command& command) override { inner_.write(command); }
  void advance(double dt) override { inner_.advance(dt); }
  double time() const override { return inner_.time(); }

 private:
  interface::RobotInterface& inner_;
  int joint_;
  double offset_;
};

struct Faults {
  int encoder_joint = -1;  ///< index in Model::joints(), −1: none
  double encoder_offset = 0.0;
  double estop_after_s =
      -1.0;  ///< the operator panel's e-stop, this long after the ECUs first armed
};

double faultNumber(const std::string& fault, const std::string& text, const char* what) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("--fault " + fault + ": expected " + what + ", got '" + text + "'");
}

/// "encoder-offset:JOINT:VALUE" or "estop-at:SECONDS".
void parseFault(const model::Model& model, const std::string& fault, Faults& out) {
  if (fault.rfind("estop-at:", 0) == 0) {
    out.estop_after_s = faultNumber(fault, fault.substr(9), "seconds after the ECUs armed");
    if (out.estop_after_s < 0)
      throw std::invalid_argument("--fault " + fault + ": expected seconds ≥ 0");
    return;
  }
  const std::string prefix = "encoder-offset:";
  const size_t colon = fault.rfind(':');
  if (fault.rfind(prefix, 0) != 0 || colon <= prefix.size())
    throw std::invalid_argument(
        "--fault: expected encoder-offset:JOINT:VALUE or estop-at:SECONDS, got '" + fault + "'");
  const std::string joint = fault.substr(prefix.size(), colon - prefix.size());
  out.encoder_offset = faultNumber(fault, fault.substr(colon + 1), "a number (rad or m)");
  for (const model::Joint& j : model.joints())
    if (j.name == joint) {
      if (!j.has_encoder)
        throw std::invalid_argument("--fault " + fault + ": " + joint + " has no encoder");
      out.encoder_joint = j.index;
      return;
    }
  throw std::invalid_argument("--fault " + fault + ": no joint '" + joint +
                              "' (see `walkex model-info`)");
}

/// The operator panel's e-stop frame (protected: alive counter and CRC), on both buses.
void sendEstop(can::Transport& bus, std::uint8_t counter) {
  for (int b = 0; b < 2; ++b) {
    can::Frame e;
    e.id = can::MessageSet::kEstopId;
    e.length = 8;
    e.data[0] = 1;
    e.bus = b;
    can::seal(e, counter);
    bus.send(e);
  }
}

/// The machine side's bus, and the options checked before anything starts.
BusSpec checkedBus(const EcuSimCommand& cmd) {
  const BusSpec spec = parseBusSpec(cmd.bus);
  if (spec.kind != BusSpec::Kind::kUdp)
    throw std::invalid_argument("--bus: ecu-sim speaks UDP only (udp:ADDR:PORT), got '" + cmd.bus +
                                "'");
  if (!(cmd.watchdog_s > 0.002)) throw std::invalid_argument("--watchdog: expected more than 2 ms");
  return spec;
}

/// truth.csv: the twin's state at 100 Hz on CLOCK_MONOTONIC, with the ECUs' state.
class TruthLog {
 public:
  explicit TruthLog(const model::Model& model) {
    os_.precision(9);
    os_ << "mono_s,sim_s,ecu_state";
    for (int i = 0; i < model.nq(); ++i) os_ << ",q" << i;
    for (int i = 0; i < model.nu(); ++i) os_ << ",u" << i;
    os_ << "\n";
  }
  void add(double now, twin::TwinInterface& twin, can::EcuState state) {
    twin.simulation().state(q_, u_);
    os_ << now << "," << twin.time() << "," << static_cast<int>(state);
    for (int i = 0; i < q_.size(); ++i) os_ << "," << q_[i];
    for (int i = 0; i < u_.size(); ++i) os_ << "," << u_[i];
    os_ << "\n";
  }
  std::string text() const { return os_.str(); }

 private:
  std::ostringstream os_;
  Eigen::VectorXd q_, u_;
};

/// ecu.json's entry for a change of the ECUs' state (a safe state with its delay after the last
/// valid command), said on stderr too.
nlohmann::json stateEvent(const can::EcuEmulator& ecu, double now, double t0, double sim_t,
                          bool progress) {
  const can::EcuState state = ecu.state();
  nlohmann::json e = {{"mono_s", now}, {"sim_s", sim_t}, {"state", stateName(state)}};
  if (state == can::EcuState::kSafeStop) {
    const double since = now - ecu.lastValidBeforeSafeState();
    e["last_valid_command_mono_s"] = ecu.lastValidBeforeSafeState();
    e["after_last_valid_command_ms"] = 1e3 * since;
    if (progress)
      std::fprintf(stderr,
                   "walkex ecu-sim: safe state at %.3f s, %.1f ms after the last valid command\n",
                   now - t0, 1e3 * since);
  } else if (progress) {
    std::fprintf(stderr, "walkex ecu-sim: %s at %.3f s\n", stateName(state), now - t0);
  }
  return e;
}

/// What the physics loop counted.
struct EcuSimStats {
  long steps = 0;
  long late_steps = 0;  ///< woke more than one physics step after its deadline
  double max_late = 0.0;
  nlohmann::json events = nlohmann::json::array();
};

nlohmann::json ecuJson(const EcuSimCommand& cmd, const Scenario& sc, std::uint64_t seed, double t0,
                       const EcuSimStats& st, twin::TwinInterface& twin,
                       const can::EcuEmulator& ecu, const RealtimeStatus& rt) {
  nlohmann::json j;
  j["command"] = "ecu-sim";
  j["bus"] = cmd.bus;
  j["scenario"] = sc.source;
  j["seed"] = seed;
  j["faults"] = cmd.faults;
  j["start_mono_s"] = t0;
  j["physics_steps"] = st.steps;
  j["simulated_s"] = twin.time();
  j["late_steps"] = st.late_steps;
  j["max_lateness_ms"] = 1e3 * st.max_late;
  j["watchdog_s"] = cmd.watchdog_s;
  j["stopped_by"] = stopSignal() != 0 ? "signal" : "duration";
  j["crashed"] = twin.simulation().crashed();
  j["ecu_rejected_frames"] = ecu.rejectedFrames();
  j["ecu_ignored_while_latched"] = ecu.ignoredWhileLatched();
  j["final_state"] = stateName(ecu.state());
  j["events"] = st.events;
  j["realtime"] = {
      {"memory_locked", rt.memory_locked}, {"sched_fifo", rt.fifo}, {"warning", rt.warning}};
  return j;
}

}  // namespace

nlohmann::json runEcuSim(const EcuSimCommand& cmd) {
  const BusSpec spec = checkedBus(cmd);
  const Scenario sc =
      loadScenario(cmd.scenario_path.empty() ? model::assetPath("scenarios/stand_flat.yaml")
                                             : resolveScenario(cmd.scenario_path, "--scenario"));
  const std::uint64_t seed = cmd.seed >= 0 ? static_cast<std::uint64_t>(cmd.seed) : sc.seed;
  const std::unique_ptr<World> world = makeWorld(sc, seed);
  const model::Model& model = world->model;
  Faults faults;
  for (const std::string& f : cmd.faults) parseFault(model, f, faults);
  twin::TwinInterface& twin = *world->twin;
  const twin::TwinOptions& options = world->twin_options;
  EncoderOffset machine_side(twin, faults.encoder_joint, faults.encoder_offset);
  const double dt = twin.simulation().timeStep();

  std::unique_ptr<can::Transport> bus = openBus(spec, BusSide::kMachine);
  const can::MessageSet set(model);
  can::EcuOptions eo;
  // The watchdog is looked at every physics step: armed one step early, it trips within
  // watchdog_s of the last valid command, not up to a step after.
  eo.timeout_s = cmd.watchdog_s - dt;
  eo.gnss_period_s = 1.0 / options.sensors.config.gnss.rate_hz;
  can::EcuEmulator ecu(machine_side, *bus, set, eo);
  installStopSignals();
  const RealtimeStatus rt = enterRealtime(70);
  if (!rt.warning.empty() && cmd.progress)
    std::cerr << "walkex ecu-sim: warning: " << rt.warning << "\n";

  std::filesystem::create_directories(cmd.out_dir);
  TruthLog truth(model);
  EcuSimStats st;

  const double t0 = std::ceil(monotonicNow() * 1e3) * 1e-3 + 0.01;
  const PeriodicDeadlines clock(t0, dt, cmd.spin_s);
  ecu.startAt(t0);
  if (cmd.progress) {
    std::cerr << "walkex ecu-sim: ready on " << cmd.bus << " (the machine's side: ports "
              << spec.port + 1 << ", " << spec.port + 3 << "), " << sc.name << ", seed " << seed
              << "\n";
  }
  can::EcuState state = ecu.state();
  long& k = st.steps;
  double armed_at = -1.0, next_estop = 0.0;
  std::uint8_t estop_counter = 0;
  const long steps = cmd.duration_s > 0 ? static_cast<long>(std::lround(cmd.duration_s / dt)) : -1;
  for (; steps < 0 || k < steps; ++k) {
    if (stopSignal() != 0) break;
    const double late = clock.waitFor(k);
    if (late > dt) ++st.late_steps;
    st.max_late = std::max(st.max_late, late);
    const double now = clock.deadline(k);
    ecu.poll(now);
    twin.advance(dt);
    if (faults.estop_after_s >= 0 && armed_at >= 0 && now >= armed_at + faults.estop_after_s &&
        now >= next_estop) {
      sendEstop(*bus, estop_counter++);  // the panel repeats it at its 50 Hz
      next_estop = now + 0.02;
    }
    if (ecu.state() != state) {
      state = ecu.state();
      if (state == can::EcuState::kOperational && armed_at < 0) armed_at = now;
      st.events.push_back(stateEvent(ecu, now, t0, twin.time(), cmd.progress));
    }
    if (k % 10 == 0) truth.add(now, twin, state);  // 100 Hz
    if (cmd.progress && k > 0 && k % 10000 == 0)
      std::fprintf(stderr, "walkex ecu-sim: %.0f s\n", k * dt);
  }
  const nlohmann::json j = ecuJson(cmd, sc, seed, t0, st, twin, ecu, rt);
  const auto out = [&](const char* name) {
    return (std::filesystem::path(cmd.out_dir) / name).string();
  };
  writeAtomically(out("truth.csv"), truth.text());
  writeAtomically(out("ecu.json"), j.dump(2) + "\n");
  if (cmd.progress)
    std::cerr << "walkex ecu-sim: stopped after " << twin.time() << " s → " << cmd.out_dir << "/\n";
  return j;
}

}  // namespace walkex::harness
