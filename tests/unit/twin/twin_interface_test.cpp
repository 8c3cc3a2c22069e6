// The twin as the controller sees it: sensors with latency and no wheel encoders, commands through
// the actuator models. Free flight (high above the ground) isolates the actuation paths.
#include <cmath>

#include <gtest/gtest.h>

#include "walkex/model/load.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/twin_interface.hpp"

namespace walkex::twin {
namespace {

struct Fixture {
  model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  model::Model model = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  terrain::Terrain terrain = terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_firm.yaml")), 1);
};

Fixture& fx() {
  static Fixture f;
  return f;
}

Eigen::VectorXd aloft() {
  Eigen::VectorXd q = fx().model.nominalConfiguration();
  q[2] = 50.0;
  return q;
}

TEST(TwinInterface, NoWheelEncodersAndPressuresOnlyOnTorqueJoints) {
  TwinInterface twin(fx().model, fx().machine, fx().terrain);
  twin.reset(aloft(), Eigen::VectorXd::Zero(fx().model.nu()));
  twin.advance(0.05);
  interface::Measurement m(fx().model);
  twin.read(m);
  for (const model::Joint& j : fx().model.joints()) {
    const int k = j.u_index - 6;
    EXPECT_EQ(std::isnan(m.joint_position[k]), j.name.ends_with("_WHEEL")) << j.name;
    EXPECT_EQ(std::isnan(m.joint_velocity[k]), j.name.ends_with("_WHEEL")) << j.name;
    EXPECT_EQ(std::isnan(m.joint_effort[k]), j.mode == model::ActuationMode::kVelocity) << j.name;
  }
  EXPECT_TRUE(m.chassis_imu.valid);
  EXPECT_TRUE(m.gnss.valid);
  EXPECT_EQ(m.true_q.size(), fx().model.nq());
}

TEST(TwinInterface, MeasurementsAreLate) {
  TwinOptions opt;
  opt.sensors.latency_s = 0.02;
  TwinInterface twin(fx().model, fx().machine, fx().terrain, opt);
  twin.reset(aloft(), Eigen::VectorXd::Zero(fx().model.nu()));
  twin.advance(0.3);
  interface::Measurement m(fx().model);
  twin.read(m);
  EXPECT_NEAR(twin.time() - m.stamp, 0.02, 1e-9);
}

TEST(TwinInterface, VelocityCommandsMeetTheTrueValveMap) {
  // A wheel spinning in the air: its drive's only load is the wheel's own inertia, so the speed
  // it reaches is the true valve map's for the current the controller's calibration sent.
  const model::Model& mdl = fx().model;
  TwinInterface twin(mdl, fx().machine, fx().terrain);
  twin.reset(aloft(), Eigen::VectorXd::Zero(mdl.nu()));
  interface::Command cmd(mdl);
  const int wheel = mdl.jointId("LF_WHEEL");
  const double commanded = 2.0;  // rad/s
  cmd.value[wheel] = commanded;
  twin.write(cmd);
  twin.advance(2.0);
  interface::Measurement m(mdl);
  twin.read(m);
  EXPECT_TRUE(std::isnan(m.joint_velocity[wheel]));  // the controller cannot see it …
  const VelocityActuatorParams p = velocityActuatorParams(*fx().machine.find("LF_WHEEL"), fx().machine.source);
  const double current = commanded / p.velocity_limit;
  const double truth = (1 + p.gain_error) * std::pow((current - p.dead_band) / (1 - p.dead_band), p.flow_exponent) *
                       p.velocity_limit;
  const double load = std::abs(twin.appliedEfforts()[wheel]);
  ASSERT_LT(load, p.effort_limit);
  const double expected = truth * (1.0 - p.load_droop * load / p.effort_limit);
  EXPECT_NEAR(m.true_u[mdl.joint(wheel).u_index], expected, 0.01 * expected);  // … but it spins
  EXPECT_GT(std::abs(truth - commanded), 0.1);  // and not at the commanded speed
}

TEST(TwinInterface, TorqueCommandsAppearInThePressuresAfterTheDeadTime) {
  const model::Model& mdl = fx().model;
  TwinOptions opt;
  opt.sensors.latency_s = 0.001;
  opt.sensors.effort_noise = 0.0;
  TwinInterface twin(mdl, fx().machine, fx().terrain, opt);
  twin.reset(aloft(), Eigen::VectorXd::Zero(mdl.nu()));
  interface::Command cmd(mdl);
  const int boom = mdl.jointId("BOOM");
  cmd.value[boom] = 5e4;
  twin.write(cmd);
  interface::Measurement m(mdl);
  twin.advance(0.025);  // inside the 30 ms dead time
  twin.read(m);
  EXPECT_EQ(m.joint_effort[boom], 0.0);
  twin.advance(0.5);
  twin.read(m);
  EXPECT_NEAR(m.joint_effort[boom], 5e4, 0.01 * 5e4);
}

}  // namespace
}  // namespace walkex::twin
