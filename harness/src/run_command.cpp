#include "walkex/harness/run_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "output.hpp"
#include "estimator_metrics.hpp"
#include "run_metrics.hpp"
#include "walkex/can/can_interface.hpp"
#include "walkex/can/candump_log.hpp"
#include "walkex/can/cannelloni.hpp"
#include "walkex/can/ecu_emulator.hpp"
#include "walkex/can/fault_injection.hpp"
#include "walkex/can/inprocess_bus.hpp"
#include "walkex/control/controller.hpp"
#include "walkex/control/estimation/truth_estimator.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
#include "walkex/model/so3.hpp"
#include "walkex/control/reference/reference_clock.hpp"
#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/harness/plan_command.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/standing_start.hpp"
#include "walkex/model/load.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/twin_interface.hpp"

namespace walkex::harness {
nlohmann::json runScenario(const RunCommand& cmd) {
  const Scenario sc = loadScenario(cmd.scenario_path);
  for (const auto& [key, value] : sc.pass_max) {
    const auto& names = RunMetrics::names();
    const auto& est_names = EstimatorMetrics::names();
    if (std::find(names.begin(), names.end(), key) == names.end() &&
        std::find(est_names.begin(), est_names.end(), key) == est_names.end())
      throw std::invalid_argument(sc.source + ": pass." + key + ": unknown metric (see docs/harness.md)");
  }
  const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  const model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  const control::ControllerConfig config = control::loadControllerConfig(control::defaultControllerPath());
  auto controller = control::makeController(cmd.controller, model, config);
  const terrain::Terrain terrain = terrain::generate(terrain::loadTerrainSpec(sc.terrain_path), sc.seed);

  const StandingStart start = settleStanding(model, terrain);
  // The plan starts where the machine stands; it knows nothing of the terrain's details.
  // A planned maneuver: planned first, on the map, from where the machine stands.
  // Or a plan written before (`--plan DIR`), e.g. one plan tracked over several seeds.
  const bool planned = sc.motion == Scenario::Motion::kPlanDrive || sc.motion == Scenario::Motion::kPlanStep;
  if (!cmd.plan_dir.empty() && !planned)
    throw std::invalid_argument("--plan: " + sc.source + " is not a planned maneuver (reference.type plan_drive or plan_step)");
  std::optional<SavedPlan> plan;
  if (planned && !cmd.plan_dir.empty()) {
    plan = loadSavedPlan(cmd.plan_dir, model, start.q);
    if (cmd.progress) std::cerr << "walkex run: " << sc.name << ": tracking the plan in " << cmd.plan_dir << "\n";
  } else if (planned) {
    if (cmd.progress) std::cerr << "walkex run: " << sc.name << ": planning …\n";
    const PlannedManeuver m = planScenario(model, terrain, sc, start.q, 1.0 / sc.control_rate_hz, nullptr,
                                           cmd.progress ? progressPrinter(std::cerr, "walkex run: " + sc.name + ": planning: ")
                                                        : plan::nlp::ProgressFn{});
    plan = SavedPlan{m.reference, planSummary(m), m.plan.report.success};
  }
  if (plan && std::abs(plan->reference.period() - 1.0 / sc.control_rate_hz) > 1e-9)
    throw std::invalid_argument("--plan: " + cmd.plan_dir + ": sampled every " + std::to_string(plan->reference.period()) +
                                " s, the scenario's control period is " + std::to_string(1.0 / sc.control_rate_hz) + " s");
  const interface::Reference reference = plan ? plan->reference : scriptedReference(model, sc, start.q);

  twin::TwinOptions options;
  options.sensors.seed = sc.seed;
  twin::TwinInterface twin(model, machine, terrain, options);
  twin.reset(start.q, Eigen::VectorXd::Zero(model.nu()), &start.efforts);
  // Over a CAN bus: the controller talks to the machine's ECUs through the codec, the in-process
  // network (arbitration, bit times) and the ECU emulator in front of the twin.
  const bool over_udp = cmd.bus == "udp";
  const bool over_bus = cmd.bus == "inproc" || over_udp;
  if (!over_bus && cmd.bus != "none") throw std::invalid_argument("--bus: expected none, inproc or udp, got '" + cmd.bus + "'");
  // udp: both sides in this process, each behind its own loopback socket pair in cannelloni's
  // format (what a lab bridge would carry); the ports come from the process id.
  const int port = 30000 + static_cast<int>(getpid() % 5000) * 4;
  std::unique_ptr<can::UdpTransport> udp_controller, udp_ecu;
  if (over_udp) {
    udp_controller = std::make_unique<can::UdpTransport>(can::UdpEndpoints{"127.0.0.1", {port, port + 2}, {port + 1, port + 3}});
    udp_ecu = std::make_unique<can::UdpTransport>(can::UdpEndpoints{"127.0.0.1", {port + 1, port + 3}, {port, port + 2}});
  }
  can::InProcessNetwork network(1e6, sc.seed);
  can::InProcessNetwork::Endpoint& controller_port = network.endpoint("controller");
  can::InProcessNetwork::Endpoint& ecu_port = network.endpoint("ecu");
  const can::MessageSet message_set(model);
  std::unique_ptr<can::EcuEmulator> ecu;
  std::unique_ptr<can::CanInterface> bus_interface;
  can::FaultOptions faults;
  faults.loss = cmd.bus_loss;
  faults.delay_s = cmd.bus_jitter_s;
  faults.jitter_s = cmd.bus_jitter_s;
  faults.seed = sc.seed + 2000;
  can::FaultyTransport controller_link(over_udp ? static_cast<can::Transport&>(*udp_controller) : controller_port, faults);
  faults.seed = sc.seed + 3000;
  can::FaultyTransport ecu_link(over_udp ? static_cast<can::Transport&>(*udp_ecu) : ecu_port, faults);
  std::ostringstream can_log;
  interface::RobotInterface* robot = &twin;
  network.setTap([&](const can::Frame& f) { can_log << can::candumpLine(f) << "\n"; });
  if (over_bus) {
    ecu = std::make_unique<can::EcuEmulator>(twin, ecu_link, message_set);
    const double dt_physics = twin.simulation().timeStep();
    bus_interface = std::make_unique<can::CanInterface>(model, controller_link, [&, dt_physics](double dt) {
      const int steps = static_cast<int>(std::lround(dt / dt_physics));
      for (int k = 0; k < steps; ++k) {
        network.advanceTo(twin.time());
        ecu->poll(twin.time());
        twin.advance(dt_physics);
      }
      network.advanceTo(twin.time());
    }, [&] {
      can::CanInterfaceOptions o;
      o.sample_age_s = options.sensors.config.joint_latency_s;
      o.gnss_period_s = 1.0 / options.sensors.config.gnss_rate_hz;
      return o;
    }());
    robot = bus_interface.get();
  }
  control::TruthEstimatorOptions eo;
  eo.seed = sc.seed + 1000;
  control::TruthEstimator estimator(eo);
  // The two-state filter on the twin's sensors (or the twin-provided state, `truth`).
  const bool use_tsif = cmd.estimator == "tsif";
  if (!use_tsif && cmd.estimator != "truth") throw std::invalid_argument("--estimator: expected tsif or truth, got '" + cmd.estimator + "'");
  control::TsifEstimator tsif(model, options.sensors.config);
  EstimatorMetrics est_metrics;
  const Scenario::SensorFaults& sf = sc.sensor_faults;
  if (sf.gnss_outage_start_s >= 0) est_metrics.setOutage(sf.gnss_outage_start_s, sf.gnss_outage_duration_s);
  bool outlier_sent = false;

  interface::Measurement m(model);
  interface::Command command(model);
  interface::ReferencePoint ref(model);
  RunMetrics metrics(model);
  std::ostringstream log;
  log << "time_s,base_x_m,base_y_m,base_z_m,roll_rad,pitch_rad,yaw_rad,ref_x_m,ref_y_m,ref_z_m,ref_roll_rad,ref_pitch_rad,"
         "ref_yaw_rad,tick_us,wbc_us";
  for (const model::Joint& j : model.joints()) log << ",q_" << j.name;
  for (const model::Joint& j : model.joints()) log << ",cmd_" << j.name;
  // The wheel–soil contact: in soft ground the traction sits at its shear limit and the compaction
  // resistance can match it — what a run's lag in mud is made of (docs/plan.md).
  for (const char* l : interface::kLegNames)
    log << ",stance_" << l << ",fn_" << l << "_n,traction_" << l << "_n,shear_limit_" << l << "_n,slip_" << l << ",resistance_" << l
        << "_n";
  log << ",ref_time_s,pace";  // the reference clock: the plan's time and its pace (docs/plan.md)
  if (use_tsif) log << ",est_err_x_m,est_err_y_m,est_err_z_m,est_err_rx_rad,est_err_ry_rad,est_err_rz_rad,est_err_vx_mps,est_err_vy_mps,est_err_vz_mps,est_nees,est_nees_pos,est_nees_att,est_nees_vel";
  log << "\n";
  const double period = 1.0 / sc.control_rate_hz;
  const int ticks = static_cast<int>(std::lround(sc.duration_s * sc.control_rate_hz));
  const auto wall0 = std::chrono::steady_clock::now();
  char row[512];
  // The clock paces planned maneuvers: a path to follow. A scripted reference is a timed test
  // signal (a drive at a set speed, posture sines at a set frequency) and keeps its own time.
  control::PaceConfig pace = config.pace;
  if (!planned) pace.enabled = false;
  control::ReferenceClock clock(reference, pace, twin.time(), &model);
  int link_ticks[3] = {0, 0, 0};  // normal, degraded, safe stop (over a bus)
  double last_tick = 0.0, last_sent_before_cut = -1.0;
  for (int k = 0; k < ticks; ++k) {
    const double t = twin.time();
    if (over_bus && cmd.bus_outage_duration_s > 0.0) {
      const bool cut = t >= cmd.bus_outage_start_s && t < cmd.bus_outage_start_s + cmd.bus_outage_duration_s;
      controller_link.setOutage(cut);
      if (cut && last_sent_before_cut < 0.0) last_sent_before_cut = last_tick;
    }
    last_tick = t;
    if (sf.gnss_outage_start_s >= 0)
      twin.setGnssOutage(t >= sf.gnss_outage_start_s && t < sf.gnss_outage_start_s + sf.gnss_outage_duration_s);
    if (sf.gnss_outlier_at_s >= 0 && !outlier_sent && t >= sf.gnss_outlier_at_s) {
      twin.injectGnssOutlier(Eigen::Vector3d(sf.gnss_outlier_m, 0.0, 0.0));
      est_metrics.setOutlier(t);
      outlier_sent = true;
    }
    robot->read(m);
    if (over_bus) twin.simulation().state(m.true_q, m.true_u);  // the harness's truth, not the bus's
    clock.sample(ref);
    const interface::EstimatedState* est_ptr = &estimator.update(m);
    if (use_tsif) {
      const auto e0 = std::chrono::steady_clock::now();
      const interface::EstimatedState& e = tsif.update(m, ref.stance, t);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - e0).count();
      if (tsif.initialised()) {
        est_ptr = &e;
        est_metrics.add(t, e, m.true_q, m.true_u, us, tsif.lastStep().gnss_used, tsif.lastStep().gnss_rejected);
      } else {
        est_metrics.addTime(us);
      }
    }
    const interface::EstimatedState& est = *est_ptr;
    clock.pace(est.position, est.linear_velocity, m.joint_position, m.joint_velocity, t, period, ref);
    controller->tick(m, est, ref, t, command);
    robot->write(command);
    if (over_bus) link_ticks[static_cast<int>(bus_interface->link())]++;
    robot->advance(period);
    metrics.add(m.true_q, m.true_u, ref, period, controller->timing().total_us, !reference.ended(ref.plan_t));
    const Eigen::Vector3d rpy = baseRollPitchYaw(m.true_q), rpy_ref = baseRollPitchYaw(ref.q);
    std::snprintf(row, sizeof row, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.1f,%.1f", t,
                  m.true_q[0], m.true_q[1], m.true_q[2], rpy.x(), rpy.y(), rpy.z(), ref.q[0], ref.q[1], ref.q[2],
                  rpy_ref.x(), rpy_ref.y(), rpy_ref.z(), controller->timing().total_us, controller->timing().wbc_us);
    log << row;
    for (const model::Joint& j : model.joints()) log << "," << m.true_q[j.q_index];
    for (int i = 0; i < model.nJoints(); ++i) log << "," << command.value[i];
    for (int l = 0; l < interface::kLegs; ++l) {
      const twin::WheelContact& c = twin.simulation().wheelContact(l);
      log << "," << ref.stance[l] << "," << c.normal_force << "," << c.traction << "," << c.shear_limit << "," << c.slip << ","
          << c.rolling_resistance;
    }
    log << "," << ref.plan_t << "," << ref.pace;
    if (use_tsif)
      for (int i = 0; i < 9; ++i) log << "," << est_metrics.last()[i];
    if (use_tsif)
      log << "," << est_metrics.lastNees() << "," << est_metrics.lastBlockNees(0) << "," << est_metrics.lastBlockNees(1) << ","
          << est_metrics.lastBlockNees(2);
    log << "\n";
    if (cmd.progress && k > 0 && k % static_cast<int>(10 * sc.control_rate_hz) == 0)
      std::cerr << "walkex run: " << sc.name << ": " << t << " / " << sc.duration_s << " s\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  nlohmann::json run;
  nlohmann::json failures_pre = nlohmann::json::array();
  run["command"] = "run";
  run["scenario"] = sc.source;
  run["controller"] = controller->name();
  run["bus"] = cmd.bus;
  if (over_bus) {
    run["bus_faults"] = {{"loss", cmd.bus_loss}, {"jitter_s", cmd.bus_jitter_s}};
    run["bus_frames_dropped"] = controller_link.dropped() + ecu_link.dropped();
    run["link_ticks"] = {{"normal", link_ticks[0]}, {"degraded", link_ticks[1]}, {"safe_stop", link_ticks[2]}};
    if (cmd.bus_outage_duration_s > 0.0) {
      // The last command frames before the cut left at the last tick before it; the machine-side
      // watchdog counts from their arrival.
      run["outage"] = {{"start_s", cmd.bus_outage_start_s}, {"duration_s", cmd.bus_outage_duration_s},
                       {"last_command_sent_s", last_sent_before_cut}, {"ecu_safe_state_at_s", ecu->safeStateEnteredAt()},
                       {"ecu_last_valid_command_s", ecu->lastValidBeforeSafeState()},
                       {"ecu_operational_again_at_s", ecu->operationalSince()},
                       {"stale_frames_ignored", ecu->ignoredWhileLatched()}};
    }
    if (!over_udp) run["bus_utilisation"] = {network.utilisation(0), network.utilisation(1)};
    if (over_udp) run["udp_sequence_gaps"] = udp_controller->sequenceGaps(0) + udp_controller->sequenceGaps(1) +
                                             udp_ecu->sequenceGaps(0) + udp_ecu->sequenceGaps(1);
    run["ecu_rejected_frames"] = ecu->rejectedFrames();
  }
  run["seed"] = sc.seed;
  run["duration_s"] = sc.duration_s;
  run["control_rate_hz"] = sc.control_rate_hz;
  run["estimator"] = use_tsif ? "tsif (two-state information filter, docs/estimation.md)"
                              : "truth (twin-provided, delayed and noisy; see docs/wbc.md)";
  run["metrics"] = metrics.finish(twin.simulation().crashed(), sc.duration_s, wall);
  // How far the paced plan fell behind the run's clock, and whether it got to its end.
  run["metrics"]["reference_lag_s"] = twin.time() - clock.time();
  run["metrics"]["reference_finished"] = clock.finished();
  if (plan) {
    run["plan"] = plan->summary;
    if (!plan->converged) failures_pre.push_back("plan: " + plan->summary.value("status", std::string("not converged")));
  }
  if (use_tsif) est_metrics.finish(run["metrics"]);
  nlohmann::json failures = failures_pre;
  if (run["metrics"]["fell"].get<bool>()) failures.push_back("fell: the machine tipped over or its body hit the ground");
  if (!clock.finished() && reference.endTime() <= sc.duration_s + 1e-6)  // a reference meant to finish in the run
    failures.push_back("the reference did not finish: paced, its clock reached " + std::to_string(clock.time()) + " of " +
                       std::to_string(reference.endTime()) + " s (a longer duration_s?)");
  nlohmann::json unchecked = nlohmann::json::array();
  for (const auto& [key, limit] : sc.pass_max) {
    if (!run["metrics"].contains(key)) {  // an est_* limit on a run with --estimator truth
      unchecked.push_back(key);
      continue;
    }
    const double v = run["metrics"][key].get<double>();
    if (!(v <= limit)) failures.push_back(key + " = " + std::to_string(v) + " > " + std::to_string(limit));
  }
  run["passed"] = failures.empty();
  if (!unchecked.empty()) run["unchecked"] = unchecked;
  run["failures"] = failures;

  std::filesystem::create_directories(cmd.out_dir);
  const auto out = [&](const char* name) { return (std::filesystem::path(cmd.out_dir) / name).string(); };
  writeAtomically(out("log.csv"), log.str());
  if (over_bus && !over_udp) writeAtomically(out("can.log"), can_log.str());  // candump -l format
  writeAtomically(out("run.json"), run.dump(2) + "\n");
  return run;
}

std::string runCommandSummary(const RunCommand& cmd, bool& passed) {
  const nlohmann::json run = runScenario(cmd);
  passed = run["passed"].get<bool>();
  const auto& m = run["metrics"];
  std::ostringstream os;
  os << run["scenario"].get<std::string>() << " with " << run["controller"].get<std::string>() << ": "
     << (passed ? "PASSED" : "FAILED") << "\n";
  char line[256];
  std::snprintf(line, sizeof line,
                "  roll max %.2f°, pitch max %.2f°, height err RMS %.3f m, xy err RMS %.3f m, attitude err max %.2f°\n"
                "  tick median %.3f ms, p99 %.3f ms, max %.3f ms; %.1f× real time\n",
                m["base_roll_max_deg"].get<double>(), m["base_pitch_max_deg"].get<double>(),
                m["base_height_err_rms_m"].get<double>(), m["base_xy_err_rms_m"].get<double>(),
                m["base_attitude_err_max_deg"].get<double>(), m["controller_tick_ms_median"].get<double>(),
                m["controller_tick_ms_p99"].get<double>(), m["controller_tick_ms_max"].get<double>(),
                m["realtime_factor"].get<double>());
  os << line;
  for (const auto& f : run["failures"]) os << "  failure: " << f.get<std::string>() << "\n";
  os << "  → " << cmd.out_dir << "/\n";
  return os.str();
}

std::string runDemo(const std::string& out_dir) {
  std::ostringstream os;
  os << "walkex demo: drive_over_bump — 8 m at 0.5 m/s, flat-ground reference, an unmapped 0.15 m bump under "
        "the LF wheel\n";
  const char* keys[] = {"base_roll_max_deg", "base_pitch_max_deg", "base_attitude_err_max_deg", "base_height_err_rms_m",
                        "base_xy_err_rms_m", "lf_hfe_range_rad", "stability_margin_min_m", "controller_tick_ms_median",
                        "controller_tick_ms_max", "realtime_factor"};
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
    std::snprintf(line, sizeof line, "  %-28s %12.4f %12.4f\n", key, runs[0]["metrics"][key].get<double>(),
                  runs[1]["metrics"][key].get<double>());
    os << line;
  }
  for (int k = 0; k < 2; ++k) {
    std::snprintf(line, sizeof line, "  %-28s %12s\n", (std::string("passed (") + controllers[k] + ")").c_str(),
                  runs[k]["passed"].get<bool>() ? "yes" : "no");
    os << line;
  }
  os << "  logs → " << out_dir << "/{wbc,joint-pd}/\n";
  return os.str();
}

}  // namespace walkex::harness
