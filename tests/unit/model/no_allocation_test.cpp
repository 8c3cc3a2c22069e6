// Once Data exists, no model algorithm allocates. Two independent guards:
// - Eigen's malloc guard, live in this executable's checked copy of the library
//   (walkex_model_checked: asserts on, EIGEN_RUNTIME_NO_MALLOC), aborts on an Eigen allocation;
// - malloc itself is interposed and counted (tests/support/allocation_counter), which catches
//   std::vector, std::string and every other allocation too.
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "model_fixtures.hpp"
#include "walkex/model/center_of_mass.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/rnea.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be built against walkex_model_checked"
#endif

namespace walkex::model {
namespace {

TEST(NoAllocation, TickUpdateAndInverseDynamicsAllocateNothing) {
  const Model& model = test::heap();
  Data data(model);
  std::mt19937 rng(73);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  const Eigen::VectorXd u = test::randomVelocity(model, rng);
  const Eigen::VectorXd ud = test::randomVelocity(model, rng);
  Matrix6Xd J(6, model.nu());
  const int frames[] = {model.frameId("LF_WHEEL_CENTER"), model.frameId("SHOVEL")};
  Vector6d sink = Vector6d::Zero();

  const long before = walkex::test::allocationCount();
  Eigen::internal::set_is_malloc_allowed(false);
  forwardKinematics(model, data, q, u);
  for (int f : frames) {
    frameJacobian(model, data, f, ReferenceFrame::kWorldAligned, J);
    frameJacobian(model, data, f, ReferenceFrame::kLocal, J);
    sink += frameBiasAcceleration(model, data, f, ReferenceFrame::kWorldAligned);
    sink += frameVelocity(model, data, f, ReferenceFrame::kLocal);
  }
  massMatrix(model, data);
  nonlinearEffects(model, data);
  centerOfMassJacobian(model, data);
  rnea(model, data, q, u, ud);
  Eigen::internal::set_is_malloc_allowed(true);
  const long allocations = walkex::test::allocationCount() - before;
  if (walkex::test::countingAllocations()) {
    EXPECT_EQ(allocations, 0);
  }
  EXPECT_TRUE(sink.allFinite());
}

TEST(NoAllocationDeathTest, EigenGuardAbortsOnAllocation) {
  // Proves the guard is live here: the same situation with an allocation must abort.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXd v(1000);
        v.setOnes();
        std::printf("%f\n", v.sum());
      },
      "heap allocation is forbidden");
}

TEST(NoAllocation, CounterSeesAllocations) {
  if (!walkex::test::countingAllocations())
    GTEST_SKIP() << "malloc is not interposed under AddressSanitizer";
  const long before = walkex::test::allocationCount();
  std::vector<double> v(100, 1.0);
  volatile double sum = 0.0;
  for (double x : v) sum = sum + x;
  EXPECT_GE(walkex::test::allocationCount() - before, 1);
  EXPECT_EQ(sum, 100.0);
}

}  // namespace
}  // namespace walkex::model
