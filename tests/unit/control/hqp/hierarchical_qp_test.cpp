// The hierarchical solver on closed-form stacks, on the lexicographic property of random
// hierarchies, and on degenerate stacks shaped like the controller's (no false "infeasible").
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "walkex/control/hqp/hierarchical_qp.hpp"
#include "wbc_shaped_stack.hpp"

namespace walkex::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::MatrixXd rows(std::initializer_list<std::initializer_list<double>> r) {
  Eigen::MatrixXd M(r.size(), r.begin()->size());
  int i = 0;
  for (const auto& row : r) {
    int j = 0;
    for (double v : row) M(i, j++) = v;
    ++i;
  }
  return M;
}
Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(v.size());
  int i = 0;
  for (double e : v) x[i++] = e;
  return x;
}

TEST(HierarchicalQp, SingleEquality) {
  HierarchicalQp hqp(2, 2, 4, 4);
  hqp.beginLevel();
  hqp.addEquality(rows({{1, 2}, {3, -1}}), vec({5, 1}));
  ASSERT_TRUE(hqp.solve());
  EXPECT_NEAR(hqp.x()[0], 1.0, 1e-9);
  EXPECT_NEAR(hqp.x()[1], 2.0, 1e-9);
  EXPECT_LE(hqp.level(0).equality_residual, 1e-9);
  EXPECT_EQ(hqp.level(0).nullspace_dim, 0);
}

TEST(HierarchicalQp, SingleInequalityGivesTheMinimumNorm) {
  HierarchicalQp hqp(2, 2, 4, 4);
  hqp.beginLevel();
  hqp.addInequality(rows({{-1, -1}}), vec({-1}));  // x₁ + x₂ ≥ 1
  ASSERT_TRUE(hqp.solve());
  EXPECT_NEAR(hqp.x()[0], 0.5, 1e-12);
  EXPECT_NEAR(hqp.x()[1], 0.5, 1e-12);
  EXPECT_EQ(hqp.level(0).slack_norm, 0.0);
  EXPECT_EQ(hqp.level(0).nullspace_dim, 2);  // inequalities do not shrink the nullspace
}

TEST(HierarchicalQp, EqualityAndInequalityInOneLevel) {
  // x₁ = 2 with x₁ + x₂ ≤ 1 → (2, −1) in the min-norm sense for x₂.
  HierarchicalQp hqp(2, 2, 4, 4);
  hqp.beginLevel();
  hqp.addEquality(rows({{1, 0}}), vec({2}));
  hqp.addInequality(rows({{1, 1}}), vec({1}));
  ASSERT_TRUE(hqp.solve());
  EXPECT_NEAR(hqp.x()[0], 2.0, 1e-8);  // O(ε) coupling through the inequality
  EXPECT_NEAR(hqp.x()[1], -1.0, 1e-8);
}

TEST(HierarchicalQp, InequalityThenMinimumNorm) {
  HierarchicalQp hqp(2, 3, 4, 4);
  hqp.beginLevel();
  hqp.addInequality(rows({{1, 1}}), vec({1}), vec({kInf}));
  hqp.beginLevel();
  hqp.addEquality(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(2));
  ASSERT_TRUE(hqp.solve());
  EXPECT_NEAR(hqp.x()[0], 0.5, 1e-9);
  EXPECT_NEAR(hqp.x()[1], 0.5, 1e-9);
  EXPECT_NEAR(hqp.level(1).equality_residual, std::sqrt(0.5), 1e-9);
}

TEST(HierarchicalQp, TopEqualitiesFixTheSolution) {
  HierarchicalQp hqp(2, 3, 6, 4);
  hqp.beginLevel();
  hqp.addEquality(rows({{-3, 1}, {-4, 1}}), vec({2, -1}));
  hqp.beginLevel();
  hqp.addInequality(rows({{1, 1}}), vec({1}), vec({kInf}));
  hqp.beginLevel();
  hqp.addEquality(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(2));
  ASSERT_TRUE(hqp.solve());
  EXPECT_NEAR(hqp.x()[0], 3.0, 1e-9);
  EXPECT_NEAR(hqp.x()[1], 11.0, 1e-9);
  EXPECT_EQ(hqp.level(0).nullspace_dim, 0);
}

TEST(HierarchicalQp, BoundsThenAnEqualityTheyLimit) {
  for (double target : {20.0, 30.0}) {
    HierarchicalQp hqp(2, 2, 4, 4);
    hqp.beginLevel();
    hqp.addInequality(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(2),
                      Eigen::VectorXd::Constant(2, 10.0));
    hqp.beginLevel();
    hqp.addEquality(rows({{1, 1}}), vec({target}));
    ASSERT_TRUE(hqp.solve());
    EXPECT_NEAR(hqp.x()[0], 10.0, 1e-7) << target;
    EXPECT_NEAR(hqp.x()[1], 10.0, 1e-7) << target;
    EXPECT_NEAR(hqp.level(1).equality_residual, target - 20.0, 1e-7) << target;
    EXPECT_EQ(hqp.level(0).slack_norm, 0.0);
  }
}

TEST(HierarchicalQp, FourForceDistributionWithLowerBounds) {
  // Vertical wheel forces at the corners (±a, ±b) carrying W with its CoM at c:
  // level 1 f ≥ f_min, level 2 force and moment balance, level 3 min ‖f‖.
  const double a = 2.4, b = 1.4, W = 1.43e5, f_min = 5e3;
  const Eigen::Vector4d px(a, a, -a, -a), py(b, -b, b, -b);
  Eigen::MatrixXd B(3, 4);
  B << Eigen::RowVector4d::Ones(), px.transpose(), py.transpose();
  for (const Eigen::Vector2d& c :
       {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(1.6, 0.9)}) {
    HierarchicalQp hqp(4, 3, 8, 4);
    hqp.beginLevel();
    hqp.addInequality(Eigen::MatrixXd::Identity(4, 4), Eigen::VectorXd::Constant(4, f_min),
                      Eigen::VectorXd::Constant(4, kInf));
    hqp.beginLevel();
    hqp.addEquality(B, Eigen::Vector3d(W, W * c.x(), W * c.y()));
    hqp.beginLevel();
    hqp.addEquality(Eigen::MatrixXd::Identity(4, 4), Eigen::VectorXd::Zero(4));
    ASSERT_TRUE(hqp.solve());
    const Eigen::VectorXd f = hqp.x();
    // Closed form: without active bounds the minimum-norm solution Bᵀ(BBᵀ)⁻¹w; the rows of B
    // are orthogonal, so f_i = W/4 + W c_x x_i/(4a²) + W c_y y_i/(4b²).
    Eigen::Vector4d expected =
        (W / 4 + W * c.x() * px.array() / (4 * a * a) + W * c.y() * py.array() / (4 * b * b))
            .matrix();
    if ((expected.array() < f_min).any()) {
      // The violating wheel sits at f_min and the other three solve the balance exactly.
      int k;
      expected.minCoeff(&k);
      Eigen::Matrix3d B3;
      Eigen::Vector3d w3 = Eigen::Vector3d(W, W * c.x(), W * c.y()) - f_min * B.col(k);
      for (int j = 0, col = 0; j < 4; ++j)
        if (j != k) B3.col(col++) = B.col(j);
      const Eigen::Vector3d rest = B3.lu().solve(w3);
      for (int j = 0, col = 0; j < 4; ++j) expected[j] = j == k ? f_min : rest[col++];
    }
    EXPECT_LE((f - expected).norm(), 1e-6 * W) << c.transpose();
    EXPECT_LE(hqp.level(1).equality_residual, 1e-6 * W);
    EXPECT_GE(f.minCoeff(), f_min - 1e-6 * W);
  }
}

TEST(HierarchicalQp, ForceDistributionBeyondReachKeepsBoundsAndMinimisesTheResidual) {
  // CoM at (2.2, 1.2), near the (+a, +b) corner: no f ≥ f_min balances it. Level 1 must hold;
  // level 2 is then the bound-constrained least squares min ½‖Bf − w‖², whose optimality
  // conditions are checked directly: zero gradient on free forces, ≥ 0 on forces at f_min.
  const double a = 2.4, b = 1.4, W = 1.43e5, f_min = 5e3;
  Eigen::MatrixXd B(3, 4);
  B << 1, 1, 1, 1, a, a, -a, -a, b, -b, b, -b;
  const Eigen::Vector3d w(W, W * 2.2, W * 1.2);
  HierarchicalQp hqp(4, 3, 8, 4);
  hqp.beginLevel();
  hqp.addInequality(Eigen::MatrixXd::Identity(4, 4), Eigen::VectorXd::Constant(4, f_min),
                    Eigen::VectorXd::Constant(4, kInf));
  hqp.beginLevel();
  hqp.addEquality(B, w);
  ASSERT_TRUE(hqp.solve());
  const Eigen::VectorXd f = hqp.x();
  EXPECT_GE(f.minCoeff(), f_min - 1e-6);
  EXPECT_GT(hqp.level(1).equality_residual, 1e3);  // really out of reach
  const Eigen::VectorXd grad = B.transpose() * (B * f - w);
  for (int i = 0; i < 4; ++i) {
    if (f[i] > f_min + 1.0) {
      EXPECT_NEAR(grad[i], 0.0, 1e-6 * W * W) << i;
    } else {
      EXPECT_GE(grad[i], -1e-6 * W * W) << i;
    }
  }
}

TEST(HierarchicalQp, ConflictingInequalitiesUseSlackAndLeaveLowerLevelsFree) {
  HierarchicalQp hqp(2, 2, 4, 4);
  hqp.beginLevel();
  hqp.addInequality(rows({{1, 0}, {-1, 0}}), vec({0, -1}));  // x₁ ≤ 0 and x₁ ≥ 1
  hqp.beginLevel();
  hqp.addEquality(rows({{0, 1}}), vec({3}));
  ASSERT_TRUE(hqp.solve());
  EXPECT_TRUE(hqp.level(0).used_slack);
  EXPECT_NEAR(hqp.x()[0], 0.5, 1e-7);  // least violation ½‖w‖²: half each
  EXPECT_NEAR(hqp.slack(0)[0], 0.5, 1e-7);
  EXPECT_NEAR(hqp.slack(0)[1], 0.5, 1e-7);
  EXPECT_NEAR(hqp.x()[1], 3.0, 1e-9);
  EXPECT_LE(hqp.level(1).equality_residual, 1e-9);
}

TEST(HierarchicalQp, ReportsTimePerLevel) {
  HierarchicalQp hqp(3, 2, 4, 4);
  hqp.beginLevel();
  hqp.addEquality(rows({{1, 1, 1}}), vec({1}));
  hqp.beginLevel();
  hqp.addEquality(Eigen::MatrixXd::Identity(3, 3), Eigen::VectorXd::Zero(3));
  ASSERT_TRUE(hqp.solve());
  EXPECT_GT(hqp.level(0).time_us, 0.0);
  EXPECT_GT(hqp.level(1).time_us, 0.0);
  EXPECT_NEAR(hqp.x()[0], 1.0 / 3, 1e-9);
}

// ---- random hierarchies -------------------------------------------------------------------

struct RandomLevel {
  Eigen::MatrixXd A, D;
  Eigen::VectorXd b, lo, hi;
};

/// A WBC-shaped level: some equality rows, some two-sided inequality rows around a feasible
/// point, with dependent and duplicated rows mixed in.
RandomLevel randomLevel(std::mt19937& rng, int n, int me, int mi, const Eigen::VectorXd& xf,
                        bool degenerate, bool consistent = false) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  RandomLevel L;
  L.A = Eigen::MatrixXd::NullaryExpr(me, n, [&] { return N(rng); });
  L.b = Eigen::VectorXd::NullaryExpr(me, [&] { return 3.0 * N(rng); });
  L.D = Eigen::MatrixXd::NullaryExpr(mi, n, [&] { return N(rng); });
  L.lo.resize(mi);
  L.hi.resize(mi);
  for (int i = 0; i < mi; ++i) {
    if (degenerate && i > 0 && i % 3 == 0) L.D.row(i) = L.D.row(i - 1) * 2.0;
    const double v = L.D.row(i).dot(xf);
    L.lo[i] = U(rng) < 0.5 ? -kInf : v - 0.2 * U(rng);
    L.hi[i] = v + 0.2 * U(rng);
  }
  if (degenerate && me >= 2) L.A.row(me - 1) = L.A.row(0);  // a repeated task row
  if (consistent) L.b = L.A * xf;                           // xf meets every task of every level
  return L;
}

void addLevel(HierarchicalQp& hqp, const RandomLevel& L) {
  hqp.beginLevel();
  if (L.A.rows()) hqp.addEquality(L.A, L.b);
  if (L.D.rows()) hqp.addInequality(L.D, L.lo, L.hi);
}

TEST(HierarchicalQp, AddingALowerLevelNeverChangesHigherLevels) {
  std::mt19937 rng(101);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 10 + trial % 31;
    const Eigen::VectorXd xf = Eigen::VectorXd::NullaryExpr(n, [&] { return N(rng); });
    std::vector<RandomLevel> levels;
    for (int k = 0; k < 4; ++k)
      levels.push_back(
          randomLevel(rng, n, 1 + (k + trial) % (n / 4), 2 + trial % 6, xf, trial % 2));
    HierarchicalQp upper(n, 5, 4 * n, 40), lower(n, 5, 4 * n, 40);
    for (int k = 0; k < 3; ++k) addLevel(upper, levels[k]);
    for (int k = 0; k < 4; ++k) addLevel(lower, levels[k]);
    ASSERT_TRUE(upper.solve()) << "trial " << trial;
    ASSERT_TRUE(lower.solve()) << "trial " << trial;
    for (int k = 0; k < 3; ++k) {
      const double tol = 1e-7 * (1.0 + levels[k].b.norm());
      EXPECT_NEAR(lower.level(k).equality_residual, upper.level(k).equality_residual, tol)
          << "trial " << trial << " level " << k;
      EXPECT_NEAR(lower.level(k).slack_norm, upper.level(k).slack_norm, 1e-7)
          << "trial " << trial << " level " << k;
    }
  }
}

TEST(HierarchicalQp, DegenerateWbcShapedStacksNeverReportFalseInfeasibility) {
  // 41 variables like the WBC (29 accelerations + 12 forces); 5 levels; ≈ 30 inequality rows,
  // most of them in the top level and carried down into an ever smaller nullspace. Every
  // stack is feasible by construction (xf meets every task), so any failure is false.
  std::mt19937 rng(202);
  std::normal_distribution<double> N(0.0, 1.0);
  const int n = 41;
  int used_slack = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd xf = Eigen::VectorXd::NullaryExpr(n, [&] { return N(rng); });
    HierarchicalQp hqp(n, 5, 80, 40);
    addLevel(hqp, randomLevel(rng, n, 6, 24, xf, true, true));  // EoM + limits, friction
    addLevel(hqp, randomLevel(rng, n, 9, 2, xf, true, true));   // base roll/pitch/height, rolling
    addLevel(hqp, randomLevel(rng, n, 12, 2, xf, true, true));  // base yaw, x, y, wheel tasks
    addLevel(hqp, randomLevel(rng, n, 6, 2, xf, true, true));   // swing / arm
    addLevel(hqp, randomLevel(rng, n, n, 0, xf, false));        // regularisation
    ASSERT_TRUE(hqp.solve()) << "trial " << trial;
    for (int k = 0; k < 5; ++k) {
      ASSERT_TRUE(hasSolution(hqp.level(k).status)) << "trial " << trial << " level " << k;
      used_slack += hqp.level(k).used_slack;
    }
    // Inequalities of every level hold: they were feasible together at xf.
    for (int k = 0; k < 5; ++k) EXPECT_LE(hqp.level(k).slack_norm, 1e-7) << trial << " " << k;
  }
  EXPECT_EQ(used_slack, 0);
}

/// The benchmark's stacks (one-sided rows, a third of them active at the feasible point, least-
/// squares tasks below the top) from fresh seeds. Before the face refinement and the widened
/// retry, 1.2 % of them reported a level infeasible (121 of 10 000, seeds 100 000 on, cold).
/// WALKEX_HQP_STACKS=10000 runs the full count of the note.
TEST(HierarchicalQp, BenchmarkShapedStacksFromFreshSeedsNeverReportFalseInfeasibility) {
  const char* env = std::getenv("WALKEX_HQP_STACKS");
  const int count = env ? std::stoi(env) : 400;
  for (const bool warm : {false, true}) {
    HqpOptions options;
    options.warm_start = warm;
    HierarchicalQp hqp(41, 5, 80, 40, options);
    int failed = 0, widened = 0;
    for (int i = 0; i < count; ++i) {
      const unsigned seed = 100000 + static_cast<unsigned>(i);
      const auto stack = testing::makeWbcShapedStack(seed);
      hqp.reset();
      for (const auto& L : stack) {
        hqp.beginLevel();
        hqp.addEquality(L.A, L.b);
        if (L.D.rows()) hqp.addInequality(L.D, L.lo, L.hi);
      }
      const bool solved = hqp.solve();
      failed += !solved;
      EXPECT_TRUE(solved) << "seed " << seed << (warm ? " warm" : " cold");
      for (int k = 0; k < 5 && solved; ++k) {
        widened += hqp.level(k).widened_hard_rows;
        // The top level's rows hold within the QP's tolerance; a widened level may move them
        // by at most its margin.
        if (k == 0) {
          EXPECT_LE(hqp.level(k).slack_norm, 1e-7) << "seed " << seed;
        }
      }
      if (solved) {  // every row of every level within its slack and the retry margin
        for (int k = 0; k < 5; ++k) {
          const Eigen::VectorXd d = stack[k].D * hqp.x() - stack[k].hi;
          for (int j = 0; j < d.size(); ++j)
            EXPECT_LE(d[j], hqp.slack(k)[j] + 1e-6 * stack[k].D.row(j).norm())
                << "seed " << seed << " level " << k << " row " << j;
        }
      }
    }
    RecordProperty(warm ? "failed_warm" : "failed_cold", failed);
    RecordProperty(warm ? "widened_warm" : "widened_cold", widened);
    std::printf("%s: %d of %d stacks failed, %d levels widened\n", warm ? "warm" : "cold", failed,
                count, widened);
  }
}

}  // namespace
}  // namespace walkex::control
