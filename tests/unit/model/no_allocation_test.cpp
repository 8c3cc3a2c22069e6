// Once Data exists, no model algorithm allocates. Two independent guards:
// - Eigen's malloc guard, live in this executable's checked copy of the library
//   (walkex_model_checked: asserts on, EIGEN_RUNTIME_NO_MALLOC), aborts on an Eigen allocation;
// - malloc itself is interposed and counted, which catches std::vector, std::string and every
//   other allocation too.
#include <atomic>
#include <cstdlib>

#include <gtest/gtest.h>

#include "model_fixtures.hpp"
#include "walkex/model/center_of_mass.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/rnea.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be built against walkex_model_checked"
#endif

namespace {
std::atomic<long> g_allocations{0};
}

#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void __libc_free(void*);
void* malloc(size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(size_t a, size_t b) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(a, b);
}
void* realloc(void* p, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
constexpr bool kCounting = true;
#else
constexpr bool kCounting = false;  // AddressSanitizer owns malloc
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

  const long before = g_allocations.load();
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
  const long allocations = g_allocations.load() - before;
  if (kCounting) {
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
  if (!kCounting) GTEST_SKIP() << "malloc is not interposed under AddressSanitizer";
  const long before = g_allocations.load();
  std::vector<double> v(100, 1.0);
  volatile double sum = 0.0;
  for (double x : v) sum = sum + x;
  EXPECT_GE(g_allocations.load() - before, 1);
  EXPECT_EQ(sum, 100.0);
}

}  // namespace
}  // namespace walkex::model
