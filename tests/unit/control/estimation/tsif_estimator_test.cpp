// The estimator's move from the sensors' sample time to the controller's clock: at constant
// acceleration, with the covariance grown by what that cannot know. Checked in closed form against
// a twin estimator fed the same samples but not moved.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include "standing_measurement.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"

#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::control {
namespace {

TEST(TsifEstimator, LatencyMoveIsAtConstantAccelerationAndGrowsTheCovariance) {
  test::StandingMachine rig(model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath()),
                            model::loadSensorConfig(model::defaultSensorPath()));
  const model::Model& m = rig.model;
  const model::SensorConfig& sensors = rig.sensors;
  interface::Measurement& meas = rig.meas;
  const auto& stance = rig.stance;
  TsifEstimator moved(m, sensors), still(m, sensors);
  constexpr double kLag = 0.05, kDt = test::StandingMachine::kDt;
  int k = 0;
  for (; k < 200; ++k) {  // aligned and settled on a still machine
    rig.sample(k);
    moved.update(meas, stance, meas.stamp + kLag);
    still.update(meas, stance);
  }
  ASSERT_TRUE(moved.initialised());
  // One jolt: 3 m/s² forward in one sample.
  const Eigen::Vector3d jolt(3.0, 0.0, 0.0);
  meas.stamp = kDt * k;
  meas.chassis_imu.specific_force += jolt;
  const interface::EstimatedState a = moved.update(meas, stance, meas.stamp + kLag);
  const interface::EstimatedState b = still.update(meas, stance);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_NEAR(a.stamp, b.stamp + kLag, 1e-12);

  // The acceleration in I, as the filter sees it (its biases and attitude).
  const estimation::BaseState& x = still.filter()->state();
  const Eigen::Vector3d a_I =
      x.R * (meas.chassis_imu.specific_force - x.ba) + Eigen::Vector3d(0, 0, -9.81);
  EXPECT_GT(a_I.x(), 2.5);
  EXPECT_LT((a.linear_velocity - (b.linear_velocity + kLag * a_I)).norm(), 1e-9);
  EXPECT_LT((a.position - (b.position + kLag * b.linear_velocity + 0.5 * kLag * kLag * a_I)).norm(),
            1e-9);

  // The velocity covariance grows by lag² × the one-step spread; on a still machine until now the
  // spread is the jolt's alone: (1 − e^(−dt/τ)) e eᵀ with e the jump of a_I.
  const Eigen::Vector3d e =
      a_I - (x.R * (meas.chassis_imu.specific_force - jolt - x.ba) + Eigen::Vector3d(0, 0, -9.81));
  const double gain = 1.0 - std::exp(-kDt / 0.2);
  const Eigen::Matrix3d dPvv = a.covariance.block<3, 3>(6, 6) - b.covariance.block<3, 3>(6, 6);
  EXPECT_NEAR(dPvv(0, 0), kLag * kLag * gain * e.x() * e.x(),
              1e-3 * kLag * kLag * gain * e.x() * e.x() + 1e-12);
  EXPECT_NEAR(dPvv(1, 1), 0.0, 1e-9);
  // The position's grows at least by lag² P_vv (the velocity's, carried over the lag).
  const Eigen::Matrix3d dPrr = a.covariance.block<3, 3>(0, 0) - b.covariance.block<3, 3>(0, 0);
  EXPECT_GE(dPrr(0, 0), kLag * kLag * b.covariance(6, 6) * 0.999);
  using Cov = Eigen::Matrix<double, 12, 12>;
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Cov>(a.covariance).eigenvalues().minCoeff(), 0.0);
}

// The aligned position is the fixes' mean less the antennas' lever arm turned by the aligned
// attitude, so its error carries the attitude's: the covariance must know the antenna midpoint
// (what the fixes saw) as well as the fixes' mean, and the base itself only as well as the tilt and
// heading allow.
TEST(TsifEstimator, AlignedPositionCarriesTheAttitudesErrorThroughTheLeverArm) {
  test::StandingMachine rig(model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath()),
                            model::loadSensorConfig(model::defaultSensorPath()));
  const model::Model& m = rig.model;
  const model::SensorConfig& sensors = rig.sensors;
  const Eigen::VectorXd& q = rig.q;
  ASSERT_EQ(sensors.gnss.antennas.size(), 2u);
  TsifEstimator est(m, sensors);
  int fixes = 0;
  for (int k = 0; k < 200 && !est.initialised(); ++k) {
    fixes += rig.sample(k);
    est.update(rig.meas, rig.stance);
  }
  ASSERT_TRUE(est.initialised());
  const Eigen::Matrix<double, 9, 9> P = est.filter()->covariance().topLeftCorner<9, 9>();
  // The antennas' midpoint in B (the base stands level at the origin's heading).
  model::Data data(m);
  model::forwardKinematics(m, data, q, Eigen::VectorXd::Zero(m.nu()));
  Eigen::Vector3d mid = Eigen::Vector3d::Zero();
  for (const auto& a : sensors.gnss.antennas) {
    const int f = m.frameId(a.frame);
    mid += 0.5 * (data.p_frame[f] + data.R_frame[f] * a.position - q.head<3>());
  }
  const Eigen::Matrix3d R = est.filter()->state().R;
  Eigen::Matrix<double, 3, 9> J =
      Eigen::Matrix<double, 3, 9>::Zero();  // δ(r + R l̄) = δr − R [l̄]× δφ
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3) = -R * model::skew(mid);
  const Eigen::Matrix3d P_mid = J * P * J.transpose();
  const double s2 = sensors.gnss.noise_m * sensors.gnss.noise_m / (2.0 * fixes);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(P_mid(i, i), s2, 1e-9 * s2) << "axis " << i;
  EXPECT_NEAR(P_mid(0, 1), 0.0, 1e-9 * s2);
  // The base's own position is uncertain by the tilt times the antennas' height on top of that.
  const double tilt2 = P(3, 3);
  EXPECT_GT(P(0, 0), s2 + 0.9 * tilt2 * mid.z() * mid.z());
}

// A still gyro is not enough to learn its bias from: a slow turn reads the same. The joints must
// have kept still too; a steering joint that travels 20 mrad over the window (what a starting
// controller does while the base turns by a milliradian) makes the alignment a moving one.
TEST(TsifEstimator, AlignsAsStillOnlyWhenTheJointsKeptStillToo) {
  for (const double travel : {0.0, 0.02}) {
    test::StandingMachine rig(
        model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath()),
        model::loadSensorConfig(model::defaultSensorPath()));
    const int steer = rig.model.jointId("LF_STEER");
    const double start = rig.meas.joint_position[steer];
    TsifEstimator est(rig.model, rig.sensors);
    const int window = static_cast<int>(rig.sensors.estimator.alignment_s / rig.kDt);
    for (int k = 0; k < 200 && !est.initialised(); ++k) {
      rig.sample(k);
      rig.meas.joint_position[steer] = start + travel * std::min(1.0, double(k) / window);
      est.update(rig.meas, rig.stance);
    }
    ASSERT_TRUE(est.initialised());
    EXPECT_EQ(est.alignedStill(), travel == 0.0) << "travel " << travel;
  }
}

}  // namespace
}  // namespace walkex::control
