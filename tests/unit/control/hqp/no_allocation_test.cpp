// A dense QP solve and a full hierarchical solve allocate nothing once constructed: Eigen's
// malloc guard is live in walkex_control_checked, and every malloc is counted.
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "walkex/control/hqp/dense_qp.hpp"
#include "walkex/control/hqp/hierarchical_qp.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be built against walkex_control_checked"
#endif

namespace walkex::control {
namespace {

TEST(HqpNoAllocation, DenseAndHierarchicalSolvesAllocateNothing) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  const int n = 41;
  const auto rnd = [&](int r, int c) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return N(rng); }));
  };
  const Eigen::VectorXd xf = rnd(n, 1);
  const Eigen::MatrixXd A1 = rnd(6, n), D1 = rnd(24, n), A2 = rnd(9, n), A3 = rnd(12, n);
  const Eigen::VectorXd b1 = A1 * xf, b2 = rnd(9, 1), b3 = rnd(12, 1);
  const Eigen::VectorXd hi1 = D1 * xf + Eigen::VectorXd::Constant(24, 0.1);
  const Eigen::VectorXd lo1 =
      Eigen::VectorXd::Constant(24, -std::numeric_limits<double>::infinity());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);

  HierarchicalQp hqp(n, 5, 80, 40);
  DenseQp qp(n, 6, 24);
  const Eigen::MatrixXd G = A3.transpose() * A3 + I;
  const Eigen::VectorXd gq = -A3.transpose() * b3;
  const Eigen::MatrixXd no_rows(0, n);
  const Eigen::VectorXd none(0);

  for (int pass = 0; pass < 2; ++pass) {  // the second pass is warm-started
    const long before = test::allocationCount();
    Eigen::internal::set_is_malloc_allowed(false);
    hqp.reset();
    hqp.beginLevel();
    hqp.addEquality(A1, b1);
    hqp.addInequality(D1, lo1, hi1);
    hqp.beginLevel();
    hqp.addEquality(A2, b2);
    hqp.beginLevel();
    hqp.addEquality(A3, b3);
    hqp.beginLevel();
    hqp.addEquality(I, zero);
    const bool ok = hqp.solve();
    const QpStatus st = qp.solve(G, gq, A1, b1, D1, lo1, hi1, none, none);
    Eigen::internal::set_is_malloc_allowed(true);
    const long allocations = test::allocationCount() - before;
    ASSERT_TRUE(ok);
    ASSERT_TRUE(hasSolution(st));
    if (test::countingAllocations()) {
      EXPECT_EQ(allocations, 0) << "pass " << pass;
    }
  }
}

}  // namespace
}  // namespace walkex::control
