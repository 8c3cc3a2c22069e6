// A controller tick (state assembly, WBC build and solve, impedance, IK, wheel loop, mixer) and
// a reference sample allocate nothing once constructed: Eigen's malloc guard is live in the
// checked libraries and every malloc is counted.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "walkex/control/controller.hpp"
#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/model/load.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be built against walkex_control_checked"
#endif

namespace walkex::control {
namespace {

TEST(ControllerNoAllocation, WbcTickAllocatesNothing) {
  const model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const ControllerConfig cfg = loadControllerConfig(defaultControllerPath());
  Eigen::VectorXd q = m.nominalConfiguration();
  q[2] = 0.9;
  StraightDrive d;
  d.start_delay = 0.0;
  const interface::Reference ref = straightDriveReference(m, q, d, 4.0, 0.01);
  WbcController c(m, cfg);
  interface::Measurement meas(m);
  interface::EstimatedState s;
  interface::ReferencePoint p(m);
  interface::Command cmd(m);
  for (int k = 0; k < 5; ++k) {
    const double t = 1.0 + 0.01 * k;
    const long before = test::allocationCount();
    Eigen::internal::set_is_malloc_allowed(false);
    ref.sample(t, p);
    for (const model::Joint& j : m.joints()) {
      meas.joint_position[j.index] = p.q[j.q_index] + 1e-3;
      meas.joint_velocity[j.index] = p.u[j.u_index];
    }
    s.position = p.q.head<3>();
    s.linear_velocity = p.u.head<3>();
    c.tick(meas, s, p, t, cmd);
    Eigen::internal::set_is_malloc_allowed(true);
    const long allocations = test::allocationCount() - before;
    ASSERT_TRUE(cmd.value.allFinite());
    if (test::countingAllocations()) {
      EXPECT_EQ(allocations, 0) << "tick " << k;
    }
  }
}

}  // namespace
}  // namespace walkex::control
