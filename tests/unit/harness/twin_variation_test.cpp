// The twin's machine apart from the controller's (a scenario's twin: block), the faults: list put
// on the twin at its times, the start pose and duration_s: auto.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/harness/fault_schedule.hpp"
#include "walkex/harness/pass_limit.hpp"
#include "walkex/harness/run_command.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/standing_start.hpp"
#include "walkex/harness/world.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/twin/twin_machine.hpp"

namespace walkex::harness {
namespace {

const std::string kAssets = WALKEX_ASSETS_DIR;

struct Nominal {
  model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  model::SensorConfig sensors = model::loadSensorConfig(model::defaultSensorPath());
  terrain::Terrain terrain =
      terrain::generate(terrain::loadTerrainSpec(kAssets + "/terrain/flat_firm.yaml"), 1);
};

const Nominal& nominal() {
  static const Nominal n;
  return n;
}

/// A scenario over flat ground with `extra` appended (a path in the assets' scenario folder, so
/// its terrain resolves).
Scenario scenario(const std::string& extra) {
  return parseScenario(
      "terrain: ../terrain/flat_firm.yaml\nduration_s: 2\nreference: {type: stand}\n" + extra,
      kAssets + "/scenarios/test_variation.yaml");
}

twin::TwinMachine twinOf(const std::string& extra) {
  const Nominal& n = nominal();
  const Scenario sc = scenario(extra);
  return twin::buildTwinMachine(n.model, n.machine, n.sensors, sc.twin, sc.source);
}

/// The message of the ConfigError that `body` raises, from parsing to building the twin's machine
/// and the fault schedule.
std::string refusal(const std::string& extra) {
  try {
    const Scenario sc = scenario(extra);
    const Nominal& n = nominal();
    twin::buildTwinMachine(n.model, n.machine, n.sensors, sc.twin, sc.source);
    FaultSchedule(n.model, sc.faults, sc.source);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << extra;
  return "";
}

/// Σ m_i · (world CoM of body i) at the nominal posture.
Eigen::Vector3d firstMoment(const model::Model& m) {
  model::Data d(m);
  model::forwardKinematics(m, d, m.nominalConfiguration());
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int i = 0; i < m.nBodies(); ++i)
    h += m.body(i).mass * (d.p_world[i] + d.R_world[i] * m.body(i).com);
  return h;
}

TEST(TwinVariation, NoBlockIsTheNominalMachine) {
  const twin::TwinMachine t = twinOf("");
  const model::Model& m = nominal().model;
  EXPECT_EQ(t.model.totalMass(), m.totalMass());
  for (int i = 0; i < m.nBodies(); ++i) {
    EXPECT_EQ(t.model.body(i).mass, m.body(i).mass);
    EXPECT_EQ(t.model.body(i).com, m.body(i).com);
    EXPECT_EQ(t.model.body(i).inertia_com, m.body(i).inertia_com);
  }
  EXPECT_TRUE(t.actuators.empty());
  EXPECT_EQ(t.sensors.gnss.noise_m, nominal().sensors.gnss.noise_m);
}

TEST(TwinVariation, HeavierCabinWithItsCentreOfMassFurtherBack) {
  const twin::TwinMachine t =
      twinOf("twin:\n  links:\n    CABIN: {mass_scale: 1.1, com_offset_m: [-0.2, 0, 0]}\n");
  const model::Model& m = nominal().model;
  const int cabin = m.bodyId("CABIN");
  const model::Body& b = m.body(cabin);
  EXPECT_NEAR(t.model.totalMass(), m.totalMass() + 0.1 * b.mass, 1e-9);
  EXPECT_NEAR(t.model.body(cabin).mass, 1.1 * b.mass, 1e-9);
  EXPECT_TRUE(t.model.body(cabin).com.isApprox(b.com + Eigen::Vector3d(-0.2, 0, 0), 1e-12));
  // Inertia scaled with the mass (inertia_scale absent: the same shape, heavier).
  EXPECT_TRUE(t.model.body(cabin).inertia_com.isApprox(1.1 * b.inertia_com, 1e-12));
  // The whole machine's first moment moves by exactly the cabin's change (closed form).
  model::Data d(m);
  model::forwardKinematics(m, d, m.nominalConfiguration());
  const Eigen::Matrix3d R = d.R_world[cabin];
  const Eigen::Vector3d p = d.p_world[cabin];
  const Eigen::Vector3d expected = firstMoment(m) - b.mass * (p + R * b.com) +
                                   1.1 * b.mass * (p + R * (b.com + Eigen::Vector3d(-0.2, 0, 0)));
  EXPECT_TRUE(firstMoment(t.model).isApprox(expected, 1e-12));
  const twin::MassSummary s = twin::massSummary(t.model);
  EXPECT_TRUE((s.com_m * s.mass_kg).isApprox(expected, 1e-12));
  // The twin's physics is that machine: Bullet has the cabin's centre of mass where it now is.
  twin::Simulation sim(t.model, nominal().terrain);
  sim.setState(m.nominalConfiguration(), Eigen::VectorXd::Zero(m.nu()));
  EXPECT_TRUE(
      sim.bulletCenterOfMass(cabin).isApprox(p + R * (b.com + Eigen::Vector3d(-0.2, 0, 0)), 1e-9));
}

TEST(TwinVariation, PayloadIsAPointMassAtTheShovel) {
  const twin::TwinMachine t = twinOf("twin:\n  payload: {mass_kg: 800, offset_m: [0, 0, 0.3]}\n");
  const model::Model& m = nominal().model;
  EXPECT_NEAR(t.model.totalMass(), m.totalMass() + 800.0, 1e-9);
  model::Data d(m);
  model::forwardKinematics(m, d, m.nominalConfiguration());
  const int f = m.frameId("SHOVEL");
  const Eigen::Vector3d at = d.p_frame[f] + d.R_frame[f] * Eigen::Vector3d(0, 0, 0.3);
  EXPECT_TRUE(firstMoment(t.model).isApprox(firstMoment(m) + 800.0 * at, 1e-12));
  // The shovel body's inertia about the origin gains the point mass's, m(|r|²I − rrᵀ).
  const int body = m.frame(f).body;
  const auto aboutOrigin = [](const model::Body& b) {
    return Eigen::Matrix3d(
        b.inertia_com +
        b.mass * (b.com.squaredNorm() * Eigen::Matrix3d::Identity() - b.com * b.com.transpose()));
  };
  const Eigen::Vector3d r =
      m.frame(f).p_body_frame + m.frame(f).R_body_frame * Eigen::Vector3d(0, 0, 0.3);
  const Eigen::Matrix3d added =
      800.0 * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  EXPECT_TRUE(aboutOrigin(t.model.body(body)).isApprox(aboutOrigin(m.body(body)) + added, 1e-9));
}

TEST(TwinVariation, ActuatorsWheelsAndSensors) {
  const twin::TwinMachine t = twinOf(
      "twin:\n"
      "  actuators:\n"
      "    legs: {dead_time_scale: 2.0}\n"
      "    LF_HFE: {friction_scale: 3.0, gain_error: -0.1}\n"
      "    wheels: {flow_limit_scale: 0.8, dead_band: 0.05}\n"
      "  wheel_radius_error_m: {all: -0.01, RH: 0.02}\n"
      "  sensors: {noise_scale: 2, bias_scale: 0}\n");
  const model::Model& m = nominal().model;
  ASSERT_EQ(static_cast<int>(t.actuators.size()), m.nJoints());
  // A later entry replaces an earlier one on the joints they share.
  EXPECT_EQ(t.actuators[m.jointId("LF_HFE")].dead_time_scale, 1.0);
  EXPECT_EQ(t.actuators[m.jointId("LF_HFE")].friction_scale, 3.0);
  EXPECT_EQ(t.actuators[m.jointId("RH_HAA")].dead_time_scale, 2.0);
  EXPECT_EQ(t.actuators[m.jointId("LF_WHEEL")].flow_limit_scale, 0.8);
  EXPECT_EQ(t.actuators[m.jointId("BOOM")].dead_time_scale, 1.0);  // not a leg's
  EXPECT_NEAR(t.model.wheelRadius(0), m.wheelRadius(0) - 0.01, 1e-15);
  EXPECT_NEAR(t.model.wheelRadius(3), m.wheelRadius(3) + 0.01, 1e-15);
  twin::Simulation sim(t.model, nominal().terrain);
  EXPECT_NEAR(sim.wheelGeometry(3).radius, m.wheelRadius(3) + 0.01, 1e-15);
  const model::SensorConfig& s = nominal().sensors;
  EXPECT_EQ(t.sensors.joints.encoder_noise, 2.0 * s.joints.encoder_noise);
  EXPECT_EQ(t.sensors.gnss.noise_m, 2.0 * s.gnss.noise_m);
  EXPECT_EQ(t.sensors.imus.chassis.gyro_bias, 0.0);
  // The parameters the twin's actuators get from them.
  const model::JointActuation& hfe = *nominal().machine.find("LF_HFE");
  const twin::TorqueActuatorParams p = twin::torqueActuatorParams(hfe, "machine.yaml");
  const twin::TorqueActuatorParams v = twin::varied(p, t.actuators[m.jointId("LF_HFE")]);
  EXPECT_EQ(v.static_friction, 3.0 * p.static_friction);
  EXPECT_NEAR(v.gain, 0.9, 1e-15);
  const twin::VelocityActuatorParams w = twin::varied(
      twin::velocityActuatorParams(*nominal().machine.find("LF_WHEEL"), "machine.yaml"),
      t.actuators[m.jointId("LF_WHEEL")]);
  const twin::VelocityActuatorParams w0 =
      twin::velocityActuatorParams(*nominal().machine.find("LF_WHEEL"), "machine.yaml");
  EXPECT_NEAR(1.0 + w.gain_error, 0.8 * (1.0 + w0.gain_error), 1e-12);
  EXPECT_NEAR(w.dead_band, w0.dead_band + 0.05, 1e-15);
}

TEST(TwinVariation, TorqueValveDeadBandAndGain) {
  twin::TorqueActuatorParams p;
  p.dead_time_s = 0.0;
  p.effort_limit = 1000.0;
  twin::ActuatorVariation v;
  v.dead_band = 0.1;
  v.gain_error = 0.2;
  twin::TorqueActuator a(twin::varied(p, v), 1e-3);
  for (int k = 0; k < 2000; ++k) a.step(80.0, 0.0);  // 1.2 · 80 = 96 < the 100 N·m band
  EXPECT_EQ(a.pressureTorque(), 0.0);
  for (int k = 0; k < 2000; ++k) a.step(500.0, 0.0);  // 1.2 · 500 − 100
  EXPECT_NEAR(a.pressureTorque(), 500.0, 1e-6);
}

TEST(TwinVariation, AnotherDescriptionMustHaveTheSameJoints) {
  // A URDF and machine.yaml with one joint renamed: both load, but the twin refuses them.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "walkex_twin_desc";
  std::filesystem::create_directories(dir);
  const auto renamed = [&](const std::string& from, const std::string& to) {
    std::ifstream in(from);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text = std::regex_replace(text, std::regex("EE_YAW\\b"), "EE_SWIVEL");
    std::ofstream(dir / to) << text;
  };
  renamed(model::defaultUrdfPath(), "other.urdf");
  renamed(model::defaultMachinePath(), "other.yaml");
  const std::string msg = refusal("twin:\n  urdf: " + (dir / "other.urdf").string() +
                                  "\n  machine: " + (dir / "other.yaml").string() + "\n");
  EXPECT_NE(msg.find("test_variation.yaml:5: twin.urdf: expected a description with the nominal "
                     "machine's joints: joint 22 is EE_SWIVEL, not EE_YAW"),
            std::string::npos)
      << msg;
  // The nominal files named as another description are accepted (and are the same machine).
  const twin::TwinMachine same = twinOf("twin:\n  urdf: " + model::defaultUrdfPath() +
                                        "\n  machine: " + model::defaultMachinePath() + "\n");
  EXPECT_EQ(same.model.totalMass(), nominal().model.totalMass());
  std::filesystem::remove_all(dir);
}

TEST(TwinVariation, BadValuesAreRefusedWithFileLineAndField) {
  const std::string f = "test_variation.yaml:";
  EXPECT_NE(refusal("twin:\n  links:\n    CABIN: {mass_scale: -1}\n")
                .find(f + "6: twin.links.CABIN.mass_scale: expected a number in (0, 10]"),
            std::string::npos);
  EXPECT_NE(refusal("twin:\n  links:\n    CABBIN: {mass_scale: 1.2}\n")
                .find(f + "6: twin.links.CABBIN: expected a link of"),
            std::string::npos);
  EXPECT_NE(refusal("twin:\n  links:\n    SHOVEL: {mass_scale: 1.2}\n")
                .find(f + "6: twin.links.SHOVEL: a fixed link, merged into body 'EE_YAW_LINK'"),
            std::string::npos);
  EXPECT_NE(refusal("twin:\n  actuators:\n    boom: {gain_error: 0.1}\n")
                .find(f + "6: twin.actuators.boom: expected a joint, a leg"),
            std::string::npos);
  EXPECT_NE(refusal("twin:\n  actuators:\n    wheels: {dead_band: 0.6}\n")
                .find(f + "6: twin.actuators.wheels.dead_band: expected a number in [0, 0.5]"),
            std::string::npos);
  EXPECT_NE(refusal("twin:\n  wheel_radius_error_m: {LM: 0.01}\n")
                .find(f + "5: twin.wheel_radius_error_m.LM: unknown key"),
            std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {type: weak_actuator, joint: BOOM, scale: 1.5}\n")
                .find(f + "5: faults[0].scale: expected a number in [0, 1]"),
            std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {type: stuck_actuator, joint: BOOMER}\n")
                .find(f + "5: faults[0].joint: expected a joint of the machine"),
            std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {type: encoder_offset, joint: LF_WHEEL, offset: 0.1}\n")
                .find(f + "5: faults[0].joint: LF_WHEEL has no encoder"),
            std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {type: sensor_dropout, sensor: lidar}\n")
                .find(f + "5: faults[0].sensor: expected a joint, chassis_imu, cabin_imu or gnss"),
            std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {type: extra_latency, latency_s: 0.05, joint: BOOM}\n")
                .find(f + "5: faults[0].joint: unknown key"),
            std::string::npos);
  try {
    parseScenario("terrain: t.yaml\nduration_s: auto\nreference: {type: stand}\n", "s.yaml");
    ADD_FAILURE() << "duration_s: auto accepted for a stand";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:2: duration_s: expected a number: a stand"),
              std::string::npos)
        << e.what();
  }
}

/// Two twins in step, the faults of `yaml` applied to one; `check` looks at both after each
/// step of `dt` up to `until` s.
template <class Check>
void faultedBeside(const std::string& yaml, double until, double dt, interface::Command cmd,
                   Check check, bool exact_sensors = false) {
  const Nominal& n = nominal();
  const Scenario sc = scenario(yaml);
  FaultSchedule schedule(n.model, sc.faults, sc.source);
  twin::TwinOptions o;
  o.sensors.config = n.sensors;
  if (exact_sensors) {  // the pressures as they are, now
    o.sensors.config.joints.latency_s = 0.0;
    o.sensors.config.joints.effort_noise = 0.0;
  }
  twin::TwinInterface clean(n.model, n.machine, n.terrain, o),
      faulted(n.model, n.machine, n.terrain, o);
  Eigen::VectorXd q = n.model.nominalConfiguration();
  q[2] = 50.0;  // aloft: the actuation paths alone
  for (twin::TwinInterface* t : {&clean, &faulted}) {
    t->reset(q, Eigen::VectorXd::Zero(n.model.nu()));
    t->write(cmd);
  }
  interface::Measurement a(n.model), b(n.model);
  while (clean.time() < until - 1e-9) {
    schedule.apply(faulted.time(), faulted);
    clean.advance(dt);
    faulted.advance(dt);
    clean.read(a);
    faulted.read(b);
    check(clean, faulted, a, b);
  }
}

TEST(ScenarioFaults, WeakActuatorDeliversItsShareOfThePressure) {
  const model::Model& m = nominal().model;
  const int boom = m.jointId("BOOM"), u = m.joint(boom).u_index;
  const double v_max = twin::torqueActuatorParams(*nominal().machine.find("BOOM"), "machine.yaml")
                           .flow_limited_speed;
  interface::Command cmd(m);
  cmd.value[boom] = 2e5;
  bool seen = false;
  double v_before = 0.0;  // the boom's speed at the start of the step
  faultedBeside(
      "faults:\n  - {type: weak_actuator, joint: BOOM, scale: 0.25, start_s: 0.1}\n", 0.101, 1e-3,
      cmd,
      [&](const twin::TwinInterface& c, const twin::TwinInterface& f, auto& a, auto& b) {
        const double pc = c.appliedEfforts()[boom], pf = f.appliedEfforts()[boom];
        if (c.time() <= 0.1 + 1e-9) {
          EXPECT_EQ(pc, pf) << c.time();
        } else {
          // The first step after the fault, from the same state: the same pressure P (what the
          // sensors read) and seal friction F; pc = P·φ − F, pf = P·φ/4 − F, with the flow
          // factor φ = 1 − (v/v_max)² of the speed the step started at.
          seen = true;
          EXPECT_EQ(a.joint_effort[boom], b.joint_effort[boom]);
          const double phi = 1.0 - (v_before / v_max) * (v_before / v_max);
          EXPECT_GT(a.joint_effort[boom], 1e5);
          EXPECT_NEAR(pc - pf, 0.75 * a.joint_effort[boom] * phi, 1e-6 * std::abs(pc));
        }
        v_before = a.true_u[u];
      },
      true);
  EXPECT_TRUE(seen);
}

TEST(ScenarioFaults, StuckActuatorHoldsItsJointWhileItLasts) {
  const model::Model& m = nominal().model;
  const int wheel = m.jointId("RF_WHEEL"), u = m.joint(wheel).u_index;
  interface::Command cmd(m);
  cmd.value[wheel] = 3.0;
  faultedBeside(
      "faults:\n  - {type: stuck_actuator, joint: RF_WHEEL, start_s: 0.5, duration_s: 1.0}\n", 3.0,
      0.01, cmd, [&](const twin::TwinInterface& c, const twin::TwinInterface&, auto& a, auto& b) {
        const double t = c.time();
        if (t > 1.2 && t < 1.5) {
          EXPECT_LT(std::abs(b.true_u[u]), 0.05) << t;
          EXPECT_GT(a.true_u[u], 2.0) << t;
        }
        if (t > 2.8) {
          EXPECT_GT(b.true_u[u], 2.0) << t;  // released at 1.5 s
        }
      });
}

TEST(ScenarioFaults, ExtraLatencyAndDropoutsWhileTheyLast) {
  const model::Model& m = nominal().model;
  const int boom = m.jointId("BOOM"), dipper = m.jointId("DIPPER");
  const double latency = nominal().sensors.joints.latency_s;
  faultedBeside(
      "faults:\n"
      "  - {type: extra_latency, latency_s: 0.05, start_s: 0.2, duration_s: 0.2}\n"
      "  - {type: sensor_dropout, sensor: BOOM, start_s: 0.2, duration_s: 0.2}\n"
      "  - {type: sensor_dropout, sensor: chassis_imu, start_s: 0.2, duration_s: 0.2}\n"
      "  - {type: sensor_dropout, sensor: gnss, start_s: 0.2, duration_s: 0.2}\n",
      0.6, 0.01, interface::Command(m),
      [&](const twin::TwinInterface& c, const twin::TwinInterface& f, auto&, auto& b) {
        const double t = c.time() - 0.01;  // the tick's start, when the schedule was applied
        const bool on = t > 0.2 - 1e-9 && t < 0.4 - 1e-9;
        EXPECT_NEAR(f.time() - b.stamp, latency + (on ? 0.05 : 0.0), 1e-9) << t;
        EXPECT_EQ(std::isnan(b.joint_position[boom]), on) << t;
        EXPECT_EQ(std::isnan(b.joint_effort[boom]), on) << t;
        EXPECT_FALSE(std::isnan(b.joint_position[dipper]));
        EXPECT_EQ(b.chassis_imu.valid, !on) << t;
        EXPECT_EQ(std::isnan(b.chassis_imu.angular_velocity.x()), on) << t;
        EXPECT_TRUE(b.cabin_imu.valid);
        if (on) {
          EXPECT_FALSE(b.gnss.valid) << t;
        }
        if (t > 0.45) {
          EXPECT_TRUE(b.gnss.valid) << t;
        }
      });
}

TEST(ScenarioFaults, EncoderOffsetIsAddedToItsReading) {
  const model::Model& m = nominal().model;
  const int dipper = m.jointId("DIPPER"), boom = m.jointId("BOOM");
  faultedBeside("faults:\n  - {type: encoder_offset, joint: DIPPER, offset: 0.02, start_s: 0.3}\n",
                0.6, 0.01, interface::Command(m),
                [&](const twin::TwinInterface& c, const twin::TwinInterface&, auto& a, auto& b) {
                  const double t = c.time() - 0.01;
                  // Same state, same noise: the readings differ by the offset alone.
                  EXPECT_NEAR(b.joint_position[dipper] - a.joint_position[dipper],
                              t > 0.3 - 1e-9 ? 0.02 : 0.0, 1e-12)
                      << t;
                  EXPECT_EQ(b.joint_position[boom], a.joint_position[boom]);
                  EXPECT_EQ(b.true_q, a.true_q);  // the machine itself is untouched
                });
}

TEST(StartPose, TheMachineSettlesWhereTheScenarioPutsIt) {
  const Nominal& n = nominal();
  const StandingStart s = settleStanding(n.model, n.terrain, {3.0, -2.0, 30.0 * M_PI / 180.0});
  EXPECT_NEAR(s.q[0], 3.0, 0.05);
  EXPECT_NEAR(s.q[1], -2.0, 0.05);
  const Eigen::Matrix3d R = model::baseQuaternion(s.q).toRotationMatrix();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 30.0 * M_PI / 180.0, 0.01);
  // Off the terrain: refused naming the scenario's start.
  try {
    makeWorld(scenario("start: {x_m: 900}\n"), 1, false);
    ADD_FAILURE() << "a start off the terrain accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "test_variation.yaml:4: start: expected a start on the terrain: wheel LF at"),
              std::string::npos)
        << e.what();
  }
}

// A machine settled on a 15° slope is handed to the twin holding itself there: its tyres with
// the soil shear they built up, its wheel drives with their oil compressed by the held torque.
// Without the shear the tyres start from none and the machine slides until they have it again.
TEST(StartPose, OnASlopeTheTwinStartsHoldingTheMachineAsItSettled) {
  const Nominal& n = nominal();
  const terrain::Terrain slope =
      terrain::generate(terrain::loadTerrainSpec(kAssets + "/terrain/slope_15deg.yaml"), 1);
  const StandingStart s = settleStanding(n.model, slope);
  twin::TwinOptions o;
  o.sensors.config = n.sensors;
  double moved[2] = {0.0, 0.0};
  for (int with_soil = 0; with_soil < 2; ++with_soil) {
    twin::TwinInterface twin(n.model, n.machine, slope, o);
    twin.reset(s.q, Eigen::VectorXd::Zero(n.model.nu()), &s.efforts, with_soil ? &s.soil : nullptr);
    Eigen::VectorXd q, u;
    while (twin.time() < 0.5 - 1e-9) {  // the held command: efforts, wheels at zero speed
      twin.advance(0.01);
      twin.simulation().state(q, u);
      moved[with_soil] = std::max(moved[with_soil], (q.head<2>() - s.q.head<2>()).norm());
    }
  }
  RecordProperty("moved_without_soil_state_m", std::to_string(moved[0]));
  RecordProperty("moved_with_soil_state_m", std::to_string(moved[1]));
  EXPECT_LT(moved[1], 0.003);
  EXPECT_GT(moved[0], 3.0 * moved[1]);
}

TEST(AutoDuration, RunsUntilTheDriveHasStoppedAndSettleMore) {
  RunCommand cmd;
  cmd.scenario_path = kAssets + "/scenarios/drive_straight_flat.yaml";
  cmd.set = {"duration_s=auto", "settle_s=2", "reference.distance_m=2"};
  cmd.out_dir = (std::filesystem::temp_directory_path() / "walkex_auto_duration").string();
  cmd.write_log = false;
  cmd.progress = false;
  const nlohmann::json run = runScenario(cmd);
  control::StraightDrive d;
  d.speed = 0.5;
  d.distance = 2.0;
  d.acceleration = 0.25;
  d.start_delay = 1.0;
  const double end = control::straightDriveEndTime(d);
  // 1 s standing, two 2 s ramps (v/a) over 1 m, the other metre at 0.5 m/s.
  EXPECT_NEAR(end, 1.0 + 2.0 * 2.0 + 1.0 / 0.5, 1e-12);
  EXPECT_NEAR(run["duration_s"].get<double>(), end + 2.0, 0.011);
  EXPECT_TRUE(run["metrics"]["reference_finished"].get<bool>());
  std::filesystem::remove_all(cmd.out_dir);
}

TEST(Curb, UnderOneWheelIsMetByThatWheelOnly) {
  RunCommand cmd;
  cmd.scenario_path = kAssets + "/scenarios/drive_curb_lf.yaml";
  cmd.out_dir = (std::filesystem::temp_directory_path() / "walkex_curb").string();
  cmd.progress = false;
  const nlohmann::json run = runScenario(cmd);
  // The contact log: where each wheel met the ground, tick by tick.
  std::ifstream in(cmd.out_dir + "/log.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  std::map<std::string, double> highest;
  std::map<std::string, size_t> column;
  for (const char* l : interface::kLegNames) {
    const auto it = std::find(header.begin(), header.end(), std::string("contact_z_") + l + "_m");
    ASSERT_NE(it, header.end()) << l;
    column[l] = static_cast<size_t>(it - header.begin());
    highest[l] = -1e9;
  }
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) cells.push_back(line);
    for (const auto& [leg, c] : column) {
      const double z = std::stod(cells.at(c));
      if (std::isfinite(z)) highest[leg] = std::max(highest[leg], z);
    }
    ++rows;
  }
  EXPECT_GT(rows, 1000);
  // LF climbs the 0.1 m curb (less its sinkage); the others never leave the level ground.
  EXPECT_GT(highest["LF"], 0.07);
  for (const char* l : {"RF", "LH", "RH"}) EXPECT_LT(highest[l], 0.01) << l;
  EXPECT_TRUE(run["passed"].get<bool>()) << run["failures"];
  EXPECT_FALSE(run["metrics"]["body_contact"].get<bool>());
  EXPECT_GT(run["metrics"]["body_clearance_min_m"].get<double>(), 0.3);
  std::filesystem::remove_all(cmd.out_dir);
}

TEST(PassLimits, ANonFiniteMetricFailsTheRunLimitedOrNotAndANanLimitIsRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  nlohmann::json metrics = {{"base_roll_max_deg", 0.4},
                            {"slide_m", nan},
                            {"wheel_sinkage_m", {{"LF", 0.02}, {"RH", -inf}}},
                            {"tipped", false},
                            {"steps", 3}};
  nlohmann::json failures = nlohmann::json::array();
  failNonFiniteMetrics(metrics, failures);
  ASSERT_EQ(failures.size(), 2u) << failures;
  EXPECT_EQ(failures[0], "metric slide_m is not finite");
  EXPECT_EQ(failures[1], "metric wheel_sinkage_m.RH is not finite");
  metrics["slide_m"] = 0.1;
  metrics["wheel_sinkage_m"]["RH"] = 0.03;
  failures = nlohmann::json::array();
  failNonFiniteMetrics(metrics, failures);
  EXPECT_TRUE(failures.empty()) << failures;
  // A limit that is not a finite number is refused where the scenario is read.
  for (const char* bad : {".nan", ".inf", "-.inf"})
    EXPECT_NE(refusal(std::string("pass:\n  slide_m: ") + bad + "\n").find("test_variation.yaml:5"),
              std::string::npos)
        << bad;
}

TEST(PassLimits, LowerBoundsAndBooleans) {
  std::map<std::string, PassLimit> pass;
  pass["stability_margin_min_m"].min = 0.3;
  pass["base_roll_max_deg"].max = 2.0;
  pass["body_clearance_min_m"].min = 0.2;
  pass["body_clearance_min_m"].max = 5.0;
  pass["tipped"].max = 0.0;
  nlohmann::json metrics = {{"stability_margin_min_m", 0.25},
                            {"base_roll_max_deg", 1.0},
                            {"body_clearance_min_m", 0.4},
                            {"tipped", true}};
  nlohmann::json failures = nlohmann::json::array(), unchecked = nlohmann::json::array();
  applyPassLimits(pass, metrics, failures, unchecked);
  ASSERT_EQ(failures.size(), 2u) << failures;
  EXPECT_EQ(failures[0].get<std::string>().rfind("stability_margin_min_m = 0.250000 < 0.300000", 0),
            0u);
  EXPECT_EQ(failures[1].get<std::string>().rfind("tipped = 1.000000 > 0.000000", 0), 0u);
  // A non-finite metric fails a lower bound as it fails an upper one.
  metrics["stability_margin_min_m"] = std::numeric_limits<double>::quiet_NaN();
  metrics["tipped"] = false;
  failures = nlohmann::json::array();
  applyPassLimits(pass, metrics, failures, unchecked);
  EXPECT_EQ(failures.size(), 1u) << failures;
  // The file's forms: a bare number is the upper bound; {min} and {min, max}; min > max refused.
  const Scenario sc =
      scenario("pass:\n  base_roll_max_deg: 2\n  stability_margin_min_m: {min: 0.3}\n");
  EXPECT_EQ(*sc.pass.at("base_roll_max_deg").max, 2.0);
  EXPECT_FALSE(sc.pass.at("base_roll_max_deg").min);
  EXPECT_EQ(*sc.pass.at("stability_margin_min_m").min, 0.3);
  EXPECT_NE(refusal("pass:\n  slide_m: {min: 0.5, max: 0.1}\n")
                .find("test_variation.yaml:5: pass.slide_m.min: expected min ≤ max"),
            std::string::npos);
  EXPECT_NE(refusal("pass:\n  slide_m: {}\n").find("pass.slide_m: expected min, max or both"),
            std::string::npos);
}

TEST(ControllerOverrides, WhatTheControllerAssumesComesFromTheScenario) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "walkex_assumed";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "s.yaml") << "terrain: " << kAssets << "/terrain/flat_firm.yaml\n"
                                << "duration_s: 0.3\nreference: {type: stand}\n"
                                << "controller_overrides: {contact.friction_coefficient: 0.3}\n";
  RunCommand cmd;
  cmd.scenario_path = (dir / "s.yaml").string();
  cmd.out_dir = (dir / "out").string();
  cmd.write_log = false;
  cmd.progress = false;
  nlohmann::json run = runScenario(cmd);
  EXPECT_EQ(run["configuration"]["values"]["controller"]["contact"]["friction_coefficient"], 0.3);
  // The command line's --set wins over the scenario's.
  cmd.set = {"controller.contact.friction_coefficient=0.2"};
  run = runScenario(cmd);
  EXPECT_EQ(run["configuration"]["values"]["controller"]["contact"]["friction_coefficient"], 0.2);
  std::filesystem::remove_all(dir);
}

TEST(ControllerOverrides, ThePyramidsAreNoWiderThanTheGroundSoilAllows) {
  // The ground all clay (tan 13° ≈ 0.23, below controller.yaml's 0.5): the controller is told.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "walkex_soil_mu";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "clay.yaml") << "extent: {x: [-5, 5], y: [-5, 5]}\nresolution: 0.1\n"
                                   << "base: {shape: flat}\n"
                                   << "soil: {friction_angle_deg: 13, cohesion: 4140}\n";
  std::ofstream(dir / "s.yaml")
      << "terrain: clay.yaml\nduration_s: 0.3\nreference: {type: stand}\n";
  RunCommand cmd;
  cmd.scenario_path = (dir / "s.yaml").string();
  cmd.out_dir = (dir / "out").string();
  cmd.write_log = false;
  cmd.progress = false;
  nlohmann::json run = runScenario(cmd);
  EXPECT_NEAR(
      run["configuration"]["values"]["controller"]["contact"]["friction_coefficient"].get<double>(),
      std::tan(13.0 * M_PI / 180.0), 1e-9);
  // On firm ground (tan 28° ≈ 0.53) the configured 0.5 stands.
  std::ofstream(dir / "s.yaml") << "terrain: " << kAssets << "/terrain/flat_firm.yaml\n"
                                << "duration_s: 0.3\nreference: {type: stand}\n";
  run = runScenario(cmd);
  EXPECT_EQ(run["configuration"]["values"]["controller"]["contact"]["friction_coefficient"], 0.5);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace walkex::harness
