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
  test::StandingMachine rig(model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath()),
                            model::loadSensorConfig(model::defaultSensorPath()));
  interface::Measurement& meas = rig.meas;
  const auto& stance = rig.stance;
  TsifEstimator est(rig.model, rig.sensors);
  int counted = 0;
  for (int k = 0; k < 300; ++k) {
    rig.sample(k);
    const bool check = est.initialised() && k > 200;
    const long before = test::allocationCount();
    if (check) Eigen::internal::set_is_malloc_allowed(false);
    const interface::EstimatedState& s = est.update(meas, stance, meas.stamp + 0.01);
    Eigen::internal::set_is_malloc_allowed(true);
    const long allocations = test::allocationCount() - before;
    if (!check) continue;
    ++counted;
    ASSERT_TRUE(s.valid);
    ASSERT_LT((s.position - rig.q.head<3>()).norm(), 0.05);
    if (test::countingAllocations()) {
      EXPECT_EQ(allocations, 0) << "tick " << k;
    }
  }
  EXPECT_GT(counted, 90);
  EXPECT_EQ(est.filter()->gnssRejected(), 0);
}

}  // namespace
}  // namespace walkex::control
