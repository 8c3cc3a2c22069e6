// The state estimator's tick allocates nothing once it runs: IMU propagation, the stance wheels'
// kinematics, the cabin gyro and GNSS fixes through the lever arms (Eigen's malloc guard is live
// in the checked libraries and every malloc is counted).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be built against walkex_control_checked"
#endif

namespace walkex::control {
namespace {

TEST(EstimatorNoAllocation, TsifTickAllocatesNothing) {
  const model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const model::SensorConfig sensors = model::loadSensorConfig(model::defaultSensorPath());
  Eigen::VectorXd q = m.nominalConfiguration();
  q[2] = 0.9;
  model::Data data(m);
  model::forwardKinematics(m, data, q, Eigen::VectorXd::Zero(m.nu()));
  interface::Measurement meas(m);
  for (const model::Joint& j : m.joints()) {
    if (!j.has_encoder) continue;
    meas.joint_position[j.u_index - 6] = q[j.q_index];
    meas.joint_velocity[j.u_index - 6] = 0.0;
  }
  meas.chassis_imu.specific_force = meas.cabin_imu.specific_force = Eigen::Vector3d(0, 0, 9.81);
  meas.chassis_imu.angular_velocity = meas.cabin_imu.angular_velocity = Eigen::Vector3d::Zero();
  meas.chassis_imu.valid = meas.cabin_imu.valid = true;
  meas.gnss.antennas = static_cast<int>(sensors.antennas.size());
  for (size_t a = 0; a < sensors.antennas.size(); ++a) {
    const int f = m.frameId(sensors.antennas[a].frame);
    meas.gnss.position[a] = data.p_frame[f] + data.R_frame[f] * sensors.antennas[a].position;
  }
  meas.gnss.valid = true;
  TsifEstimator est(m, sensors);
  const std::array<bool, interface::kLegs> stance{true, true, true, true};
  int counted = 0;
  for (int k = 0; k < 300; ++k) {
    meas.stamp = 0.01 * k;
    if (k % 10 == 0) meas.gnss.stamp = meas.stamp;
    const bool check = est.initialised() && k > 200;
    const long before = test::allocationCount();
    if (check) Eigen::internal::set_is_malloc_allowed(false);
    const interface::EstimatedState& s = est.update(meas, stance, meas.stamp + 0.01);
    Eigen::internal::set_is_malloc_allowed(true);
    const long allocations = test::allocationCount() - before;
    if (!check) continue;
    ++counted;
    ASSERT_TRUE(s.valid);
    ASSERT_LT((s.position - q.head<3>()).norm(), 0.05);
    if (test::countingAllocations()) {
      EXPECT_EQ(allocations, 0) << "tick " << k;
    }
  }
  EXPECT_GT(counted, 90);
  EXPECT_EQ(est.filter()->gnssRejected(), 0);
}

}  // namespace
}  // namespace walkex::control
