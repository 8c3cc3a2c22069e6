// The state estimator's tick allocates nothing once it runs: IMU propagation, the stance wheels'
// kinematics, the cabin gyro and GNSS fixes through the lever arms (Eigen's malloc guard is live
// in the checked libraries and every malloc is counted).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "standing_measurement.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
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
  interface::Measurement meas = test::standingMeasurement(m, sensors, q);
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
