// A random stack shaped like the whole-body controller's, for the hierarchical QP's benchmark
// and tests: 41 variables (29 accelerations + 12 contact forces), 5 levels with 6 / 9 / 12 / 6 /
// 41 equality rows and 24 / 0 / 2 / 2 / 0 one-sided inequality rows (friction pyramids, normal-
// force minimum and limits at the top). The top level's equalities and every level's
// inequalities hold at one point xf, about a third of them with equality, so every stack is
// feasible: a level that reports "infeasible" is wrong. Levels 2–4 are least-squares tasks
// that cannot all be met (their targets are random), as in the controller.
#pragma once

#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace walkex::testing {

struct StackLevel {
  Eigen::MatrixXd A, D;
  Eigen::VectorXd b, lo, hi;
};

/// N is the caller's so that it can go on drawing from the same sequence.
inline std::vector<StackLevel> makeWbcShapedStack(std::mt19937& rng,
                                                  std::normal_distribution<double>& N) {
  constexpr int n = 41;
  const auto rnd = [&](int r, int c) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return N(rng); }));
  };
  const int me[5] = {6, 9, 12, 6, n}, mi[5] = {24, 0, 2, 2, 0};
  std::vector<StackLevel> stack;
  const Eigen::VectorXd xf = rnd(n, 1);
  for (int k = 0; k < 5; ++k) {
    StackLevel L;
    L.A = k == 4 ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n)) : rnd(me[k], n);
    L.b = k == 0   ? Eigen::VectorXd(L.A * xf)
          : k == 4 ? Eigen::VectorXd::Zero(n)
                   : Eigen::VectorXd(3.0 * rnd(me[k], 1));
    L.D = rnd(mi[k], n);
    // Bounds placed so that about a third of the rows end up active.
    L.hi = L.D * xf + 0.3 * rnd(mi[k], 1).cwiseAbs();
    L.lo = Eigen::VectorXd::Constant(mi[k], -std::numeric_limits<double>::infinity());
    stack.push_back(L);
  }
  return stack;
}

inline std::vector<StackLevel> makeWbcShapedStack(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  return makeWbcShapedStack(rng, N);
}

}  // namespace walkex::testing
