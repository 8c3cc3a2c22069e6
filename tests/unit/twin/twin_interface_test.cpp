// The twin as the controller sees it: sensors with latency and no wheel encoders, commands through
// the actuator models. Free flight (high above the ground) isolates the actuation paths.
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "walkex/model/load.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/twin_interface.hpp"

namespace walkex::twin {
namespace {

struct Fixture {
  model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  terrain::Terrain terrain =
      terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_firm.yaml")), 1);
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
    const int k = j.index;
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
  opt.sensors.config.joints.latency_s = 0.02;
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
  const VelocityActuatorParams p =
      velocityActuatorParams(*fx().machine.find("LF_WHEEL"), fx().machine.source);
  const double current = commanded / p.velocity_limit;
  const double truth = (1 + p.gain_error) *
                       std::pow((current - p.dead_band) / (1 - p.dead_band), p.flow_exponent) *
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
  opt.sensors.config.joints.latency_s = 0.001;
  opt.sensors.config.joints.effort_noise = 0.0;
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

TEST(TwinInterface, FaultHooks) {
  const model::Model& mdl = fx().model;
  TwinOptions opt;
  opt.sensors.config.joints.latency_s = 0.01;
  TwinInterface twin(mdl, fx().machine, fx().terrain, opt);
  twin.reset(aloft(), Eigen::VectorXd::Zero(mdl.nu()));
  interface::Measurement m(mdl);
  const int boom = mdl.jointId("BOOM"), wheel = mdl.jointId("RF_WHEEL");
  // Sensor dropout and GNSS outage.
  twin.setSensorDropout(boom, true);
  twin.setGnssOutage(true);
  twin.advance(0.2);
  twin.read(m);
  EXPECT_TRUE(std::isnan(m.joint_position[boom]));
  EXPECT_TRUE(std::isnan(m.joint_effort[boom]));
  EXPECT_FALSE(std::isnan(m.joint_position[mdl.jointId("DIPPER")]));
  EXPECT_FALSE(m.gnss.valid);
  twin.setSensorDropout(boom, false);
  twin.setGnssOutage(false);
  twin.advance(0.2);
  twin.read(m);
  EXPECT_FALSE(std::isnan(m.joint_position[boom]));
  EXPECT_TRUE(m.gnss.valid);
  // Extra latency.
  twin.setExtraLatency(0.05);
  twin.read(m);
  EXPECT_NEAR(twin.time() - m.stamp, 0.06, 1e-9);
  EXPECT_THROW(twin.setExtraLatency(1.0), std::invalid_argument);
  // A stuck valve holds its joint whatever is commanded; a free one follows.
  interface::Command cmd(mdl);
  cmd.value[wheel] = 3.0;
  cmd.value[mdl.jointId("LF_WHEEL")] = 3.0;
  twin.setActuatorStuck(wheel, true);
  twin.write(cmd);
  twin.advance(1.0);
  twin.read(m);
  EXPECT_LT(std::abs(m.true_u[mdl.joint(wheel).u_index]), 0.05);
  EXPECT_GT(m.true_u[mdl.joint(mdl.jointId("LF_WHEEL")).u_index], 2.0);
}

TEST(TwinInterface, CabinImuSeesTheSlewRate) {
  const model::Model& mdl = fx().model;
  TwinOptions opt;
  for (model::ImuConfig* imu : {&opt.sensors.config.imus.chassis, &opt.sensors.config.imus.cabin})
    imu->gyro_noise = imu->gyro_bias = 0.0;
  TwinInterface twin(mdl, fx().machine, fx().terrain, opt);
  twin.reset(aloft(), Eigen::VectorXd::Zero(mdl.nu()));
  interface::Command cmd(mdl);
  const int turn = mdl.jointId("TURN");
  cmd.value[turn] = 0.3;
  twin.write(cmd);
  twin.advance(1.0);
  interface::Measurement m(mdl);
  twin.read(m);
  ASSERT_TRUE(m.cabin_imu.valid);
  // Both gyros measure the same instant: the cabin's z rate is the chassis' plus the slew rate
  // (TURN turns about the chassis z, so z is unchanged by the rotation between them).
  const double slew = m.cabin_imu.angular_velocity.z() - m.chassis_imu.angular_velocity.z();
  EXPECT_GT(slew, 0.05);
  EXPECT_NEAR(slew, m.joint_velocity[turn],
              5 * opt.sensors.config.joints.encoder_velocity_noise);  // same snapshot
}

TEST(TwinInterface, GnssAntennasSitOnTheCabinAndTurnWithIt) {
  // sensors.yaml's two roof antennas, noise off: their fixes are the cabin frame's lever arms,
  // so slewing TURN by θ turns the baseline by θ about the slewing axis.
  const model::Model& mdl = fx().model;
  TwinOptions opt;
  opt.sensors.config.gnss.noise_m = 0.0;
  ASSERT_EQ(opt.sensors.config.gnss.antennas.size(), 2u);
  TwinInterface twin(mdl, fx().machine, fx().terrain, opt);
  Eigen::VectorXd q = aloft();
  const int turn = mdl.jointId("TURN");
  const auto baselineAt = [&](double angle) {
    q[mdl.joint(turn).q_index] = angle;
    twin.reset(q, Eigen::VectorXd::Zero(mdl.nu()));
    twin.advance(0.001);  // the first physics step takes the first fix
    interface::Measurement m(mdl);
    twin.read(m);
    EXPECT_TRUE(m.gnss.valid);
    EXPECT_EQ(m.gnss.antennas, 2);
    return std::pair<Eigen::Vector3d, Eigen::Vector3d>(m.gnss.position[0], m.gnss.position[1]);
  };
  const auto [a0, b0] = baselineAt(0.0);
  // Straight: the antennas are at their lever arms from the CABIN frame (TURN at 0.516 m above
  // BASE).
  EXPECT_NEAR((a0 - b0).norm(), 1.8, 1e-3);
  EXPECT_NEAR(a0.z() - q[2], 0.516 + 1.4, 5e-3);
  EXPECT_NEAR(a0.x() - q[0], -1.8, 5e-3);
  const auto [a1, b1] = baselineAt(0.5);
  const Eigen::Vector3d d0 = a0 - b0, d1 = a1 - b1;
  EXPECT_NEAR(std::atan2(d1.y(), d1.x()) - std::atan2(d0.y(), d0.x()), 0.5, 1e-3);
}

TEST(TwinInterface, ImuBiasesAreDrawnPerSeedAndHeld) {
  // At rest aloft (free fall: no rotation), the gyro's mean is its bias: nonzero, the same for
  // the same seed, different for another, and about as large as sensors.yaml says.
  const model::Model& mdl = fx().model;
  const auto meanGyro = [&](std::uint64_t seed) {
    TwinOptions opt;
    opt.sensors.seed = seed;
    opt.sensors.config.imus.averaging_window_s =
        1e-3;  // one physics step: the instant true_u is of
    TwinInterface twin(mdl, fx().machine, fx().terrain, opt);
    twin.reset(aloft(), Eigen::VectorXd::Zero(mdl.nu()));
    interface::Measurement m(mdl);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = 0; k < 400; ++k) {
      twin.advance(0.01);
      twin.read(m);
      sum += m.chassis_imu.angular_velocity - m.true_u.segment<3>(3);
    }
    return Eigen::Vector3d(sum / 400.0);
  };
  const double sigma = TwinOptions{}.sensors.config.imus.chassis.gyro_bias;
  const Eigen::Vector3d b1 = meanGyro(1), b1_again = meanGyro(1), b2 = meanGyro(2);
  EXPECT_EQ(b1, b1_again);
  EXPECT_GT((b1 - b2).norm(), 0.5 * sigma);
  EXPECT_GT(b1.norm(), 0.1 * sigma);
  EXPECT_LT(b1.norm(), 5.0 * sigma);
}

TEST(TwinInterface, ImuOutputsTheMeanOverItsWindow) {
  // The cabin slews, the base reacts: the gyro reads the mean true rate over the window ending at
  // the sample time, the accelerometer the mean acceleration (the velocity change) less gravity.
  const model::Model& mdl = fx().model;
  TwinOptions opt;
  for (model::ImuConfig* imu : {&opt.sensors.config.imus.chassis, &opt.sensors.config.imus.cabin})
    imu->gyro_noise = imu->gyro_bias = imu->accelerometer_noise = imu->accelerometer_bias = 0.0;
  const double window = opt.sensors.config.imus.averaging_window_s;
  TwinInterface twin(mdl, fx().machine, fx().terrain, opt);
  twin.reset(aloft(), Eigen::VectorXd::Zero(mdl.nu()));
  interface::Command cmd(mdl);
  cmd.value[mdl.jointId("TURN")] = 0.5;
  twin.write(cmd);
  const double dt = twin.simulation().timeStep();
  std::vector<double> stamps;
  std::vector<Eigen::VectorXd> qs, us;
  Eigen::VectorXd q, u;
  for (int k = 0; k < 400; ++k) {
    twin.advance(dt);
    twin.simulation().state(q, u);
    stamps.push_back(twin.time());
    qs.push_back(q);
    us.push_back(u);
  }
  interface::Measurement m(mdl);
  twin.read(m);
  const int n = static_cast<int>(std::lround(window / dt));
  int s = 0;
  while (std::abs(stamps[s] - m.stamp) > 0.5 * dt) ++s;
  Eigen::Vector3d w_mean = Eigen::Vector3d::Zero();
  for (int k = s - n + 1; k <= s; ++k) w_mean += us[k].segment<3>(3) / n;
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(qs[s][6], qs[s][3], qs[s][4], qs[s][5]).normalized().toRotationMatrix();
  const Eigen::Vector3d f =
      R.transpose() * ((us[s].head<3>() - us[s - n].head<3>()) / (n * dt) - mdl.gravity());
  EXPECT_GT(w_mean.norm(), 1e-3);  // the base does turn
  EXPECT_LT((m.chassis_imu.angular_velocity - w_mean).norm(), 1e-9 * (1 + w_mean.norm()));
  EXPECT_LT((m.chassis_imu.specific_force - f).norm(), 1e-9 * (1 + f.norm()));
  // The instantaneous rate at the sample time is not what it reads (the window does something).
  EXPECT_GT((m.chassis_imu.angular_velocity - us[s].segment<3>(3)).norm(), 1e-6);
}

}  // namespace
}  // namespace walkex::twin
