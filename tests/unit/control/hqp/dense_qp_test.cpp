// The dense QP against closed forms, against Ipopt on random problems (including degenerate and
// ill-conditioned ones), on KKT conditions, and on its statuses.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "ipopt_qp.hpp"
#include "walkex/control/hqp/dense_qp.hpp"

namespace walkex::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Qp {
  Eigen::MatrixXd G, C, A;
  Eigen::VectorXd g, d, lower, upper, lb, ub;
  explicit Qp(int n)
      : G(Eigen::MatrixXd::Identity(n, n)), C(0, n), A(0, n), g(Eigen::VectorXd::Zero(n)) {}
};

QpStatus solve(DenseQp& qp, const Qp& p) {
  return qp.solve(p.G, p.g, p.C, p.d, p.A, p.lower, p.upper, p.lb, p.ub);
}

/// ‖Gx + g − Cᵀλ − Aᵀμ − ν‖ plus sign and complementarity violations, relative to the terms'
/// size: zero at a KKT point.
double kktError(const Qp& p, const DenseQp& qp) {
  const Eigen::VectorXd x = qp.x();
  Eigen::VectorXd grad = p.G * x + p.g;
  Eigen::VectorXd stat = grad;
  if (p.C.rows()) stat -= p.C.transpose() * qp.equalityMultipliers();
  if (p.A.rows()) stat -= p.A.transpose() * qp.rowMultipliers();
  if (p.lb.size()) stat -= qp.boundMultipliers();
  const double scale = 1.0 + grad.lpNorm<Eigen::Infinity>();
  double err = stat.lpNorm<Eigen::Infinity>() / scale;
  for (int i = 0; i < p.A.rows(); ++i) {
    const double v = p.A.row(i).dot(x), mu = qp.rowMultipliers()[i];
    const double rs = std::max(1.0, p.A.row(i).norm());
    err = std::max(err, std::max(p.lower[i] - v, v - p.upper[i]) / rs);  // feasibility
    if (mu > 0) err = std::max(err, std::abs(v - p.lower[i]) * mu / (scale * rs));
    if (mu < 0) err = std::max(err, std::abs(p.upper[i] - v) * -mu / (scale * rs));
  }
  for (int i = 0; i < p.lb.size(); ++i) {
    const double nu = qp.boundMultipliers()[i];
    err = std::max(err, std::max(p.lb[i] - x[i], x[i] - p.ub[i]));
    if (nu > 0) err = std::max(err, std::abs(x[i] - p.lb[i]) * nu / scale);
    if (nu < 0) err = std::max(err, std::abs(p.ub[i] - x[i]) * -nu / scale);
  }
  for (int i = 0; i < p.C.rows(); ++i)
    err = std::max(err, std::abs(p.C.row(i).dot(x) - p.d[i]) / std::max(1.0, p.C.row(i).norm()));
  return err;
}

// ---- closed forms ------------------------------------------------------------------------

TEST(DenseQp, UnconstrainedMinimum) {
  Qp p(2);
  p.G << 2, 0, 0, 4;
  p.g << -2, -8;
  DenseQp qp(2, 0, 0);
  ASSERT_EQ(solve(qp, p), QpStatus::kOptimal);
  EXPECT_NEAR(qp.x()[0], 1.0, 1e-14);
  EXPECT_NEAR(qp.x()[1], 2.0, 1e-14);
  EXPECT_NEAR(qp.objective(), -9.0, 1e-13);
}

TEST(DenseQp, SingleEquality) {
  // min ½‖x‖² s.t. x₁ + x₂ = 2 → (1, 1), λ = 1.
  Qp p(2);
  p.C = Eigen::RowVector2d(1, 1);
  p.d = Eigen::VectorXd::Constant(1, 2.0);
  DenseQp qp(2, 1, 0);
  ASSERT_EQ(solve(qp, p), QpStatus::kOptimal);
  EXPECT_NEAR(qp.x()[0], 1.0, 1e-14);
  EXPECT_NEAR(qp.x()[1], 1.0, 1e-14);
  EXPECT_NEAR(qp.equalityMultipliers()[0], 1.0, 1e-14);
}

TEST(DenseQp, SingleInequalityActiveAndInactive) {
  Qp p(2);
  p.A = Eigen::RowVector2d(1, 1);
  p.lower = Eigen::VectorXd::Constant(1, 1.0);
  p.upper = Eigen::VectorXd::Constant(1, kInf);
  DenseQp qp(2, 0, 1);
  ASSERT_EQ(solve(qp, p), QpStatus::kOptimal);  // active: (0.5, 0.5)
  EXPECT_NEAR(qp.x()[0], 0.5, 1e-14);
  EXPECT_NEAR(qp.x()[1], 0.5, 1e-14);
  EXPECT_NEAR(qp.rowMultipliers()[0], 0.5, 1e-14);
  p.lower[0] = -1.0;  // inactive: the unconstrained minimum 0
  ASSERT_EQ(solve(qp, p), QpStatus::kOptimal);
  EXPECT_LE(qp.x().norm(), 1e-15);
  EXPECT_EQ(qp.rowMultipliers()[0], 0.0);
}

TEST(DenseQp, UpperSideAndBoundsHaveSignedMultipliers) {
  // min ½‖x − (3, −5)‖²  s.t.  x₁ − x₂ ≤ 2,  −1 ≤ x₂: both strictly active at (1, −1),
  // gradient (−2, 4) = −2·(1, −1) + 2·e₂.
  Qp p(2);
  p.g << -3, 5;
  p.A = Eigen::RowVector2d(1, -1);
  p.lower = Eigen::VectorXd::Constant(1, -kInf);
  p.upper = Eigen::VectorXd::Constant(1, 2.0);
  p.lb = Eigen::Vector2d(-kInf, -1.0);
  p.ub = Eigen::Vector2d(kInf, kInf);
  DenseQp qp(2, 0, 1);
  ASSERT_EQ(solve(qp, p), QpStatus::kOptimal);
  // x₂ = −1 (bound), then x₁ = min(3, 2 + x₂) = 1.
  EXPECT_NEAR(qp.x()[0], 1.0, 1e-13);
  EXPECT_NEAR(qp.x()[1], -1.0, 1e-13);
  EXPECT_NEAR(qp.rowMultipliers()[0], -2.0, 1e-12);
  EXPECT_NEAR(qp.boundMultipliers()[1], 2.0, 1e-12);
  EXPECT_LE(kktError(p, qp), 1e-12);
}

TEST(DenseQp, ReportsInfeasible) {
  Qp p(2);
  p.A.resize(2, 2);
  p.A << 1, 0, 1, 0;
  p.lower = Eigen::Vector2d(1.0, -kInf);
  p.upper = Eigen::Vector2d(kInf, 0.0);  // x₁ ≥ 1 and x₁ ≤ 0
  DenseQp qp(2, 0, 2);
  EXPECT_EQ(solve(qp, p), QpStatus::kInfeasible);
  // An equality against a bound.
  Qp q(2);
  q.C = Eigen::RowVector2d(1, 0);
  q.d = Eigen::VectorXd::Constant(1, 5.0);
  q.lb = Eigen::Vector2d(-kInf, -kInf);
  q.ub = Eigen::Vector2d(4.0, kInf);
  DenseQp qp2(2, 1, 0);
  EXPECT_EQ(solve(qp2, q), QpStatus::kInfeasible);
}

TEST(DenseQp, RedundantEqualitiesAreSkippedOrInfeasible) {
  Qp p(3);
  p.C.resize(2, 3);
  p.C << 1, 1, 0, 2, 2, 0;
  p.d = Eigen::Vector2d(1.0, 2.0);  // the same plane twice
  DenseQp qp(3, 2, 0);
  ASSERT_EQ(solve(qp, p), QpStatus::kRedundantEqualities);
  EXPECT_TRUE(hasSolution(qp.status()));
  EXPECT_NEAR(qp.x()[0], 0.5, 1e-14);
  p.d[1] = 3.0;  // parallel planes
  EXPECT_EQ(solve(qp, p), QpStatus::kInfeasible);
}

TEST(DenseQp, IterationLimitIsNotASolution) {
  Qp p(4);
  p.g = -Eigen::VectorXd::Ones(4) * 10;
  p.lb = Eigen::VectorXd::Constant(4, -kInf);
  p.ub = Eigen::VectorXd::Ones(4);  // all four bounds become active
  QpOptions opt;
  opt.max_iterations = 2;
  DenseQp qp(4, 0, 0, opt);
  EXPECT_EQ(solve(qp, p), QpStatus::kIterationLimit);
  EXPECT_FALSE(hasSolution(qp.status()));
}

TEST(DenseQp, RejectsInvalidInput) {
  Qp p(2);
  p.G << 1, 0, 0, -1;  // indefinite
  DenseQp qp(2, 0, 1);
  EXPECT_EQ(solve(qp, p), QpStatus::kInvalidInput);
  Qp q(2);
  q.A = Eigen::RowVector2d(1, 0);
  q.lower = Eigen::VectorXd::Constant(1, 1.0);
  q.upper = Eigen::VectorXd::Constant(1, 0.0);  // lower > upper
  EXPECT_EQ(solve(qp, q), QpStatus::kInvalidInput);
  Qp big(3);  // beyond capacity
  EXPECT_EQ(solve(qp, big), QpStatus::kInvalidInput);
}

// ---- random problems against Ipopt ------------------------------------------------------

enum class Kind { kWellConditioned, kIllConditioned, kDegenerate };

/// A feasible random QP: constraints placed around a random feasible point, the unconstrained
/// minimum pushed away from it so that a good share of the constraints is active.
Qp randomQp(std::mt19937& rng, int n, Kind kind) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Qp p(n);
  Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return N(rng); });
  if (kind == Kind::kIllConditioned) {
    // Eigenvalues spread over 1e-6 … 1: condition number 1e6.
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    const Eigen::MatrixXd Q = qr.householderQ();
    Eigen::VectorXd ev(n);
    for (int i = 0; i < n; ++i) ev[i] = std::pow(10.0, -6.0 * i / (n - 1));
    p.G = Q * ev.asDiagonal() * Q.transpose();
    p.G = 0.5 * (p.G + p.G.transpose());
  } else {
    p.G = M.transpose() * M / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
  }
  const Eigen::VectorXd xf = Eigen::VectorXd::NullaryExpr(n, [&] { return N(rng); });
  p.g = -p.G * (xf + 3.0 * Eigen::VectorXd::NullaryExpr(n, [&] { return N(rng); }));
  const int me = n / 5, mi = n;
  p.C = Eigen::MatrixXd::NullaryExpr(me, n, [&] { return N(rng); });
  p.d = p.C * xf;
  p.A = Eigen::MatrixXd::NullaryExpr(mi, n, [&] { return N(rng); });
  p.lower.resize(mi);
  p.upper.resize(mi);
  for (int i = 0; i < mi; ++i) {
    const double v = p.A.row(i).dot(xf);
    p.lower[i] = U(rng) < 0.3 ? -kInf : v - U(rng);
    p.upper[i] = U(rng) < 0.3 ? kInf : v + U(rng);
  }
  p.lb = (xf.array() - 1.0 - Eigen::ArrayXd::NullaryExpr(n, [&] { return U(rng); })).matrix();
  p.ub = (xf.array() + 1.0 + Eigen::ArrayXd::NullaryExpr(n, [&] { return U(rng); })).matrix();
  if (kind == Kind::kDegenerate) {
    // Duplicated rows, a row that is a combination of two others, a consistent duplicate
    // equality, and rows through xf itself (weakly active at a common point).
    for (int i = 0; i + 3 < mi; i += 4) {
      p.A.row(i + 1) = p.A.row(i);
      p.lower[i + 1] = p.lower[i];
      p.upper[i + 1] = p.upper[i];
      p.A.row(i + 2) = 0.5 * (p.A.row(i) + p.A.row(i + 3));
      const double v = p.A.row(i + 2).dot(xf);
      p.lower[i + 2] = v;
      p.upper[i + 2] = v + 1.0;
    }
    if (me >= 2) {
      p.C.row(me - 1) = 2.0 * p.C.row(0);
      p.d[me - 1] = 2.0 * p.d[0];
    }
  }
  return p;
}

/// The same QP without rows that repeat an earlier one (a multiple of it, for equalities):
/// identical feasible set and objective, but without the dependent active rows that interior-
/// point methods (which assume LICQ) stall on. The oracle gets this form; our solver the raw one.
Qp withoutRepeatedRows(const Qp& p) {
  Qp q = p;
  std::vector<int> keep_eq, keep_rows;
  for (int i = 0; i < p.C.rows(); ++i) {
    bool repeat = false;
    for (int j : keep_eq) {
      const double alpha = p.C.row(i).dot(p.C.row(j)) / p.C.row(j).squaredNorm();
      repeat |= (p.C.row(i) - alpha * p.C.row(j)).norm() <= 1e-14 * p.C.row(i).norm();
    }
    if (!repeat) keep_eq.push_back(i);
  }
  for (int i = 0; i < p.A.rows(); ++i) {
    int same = -1;
    for (size_t k = 0; k < keep_rows.size(); ++k)
      if (p.A.row(i) == p.A.row(keep_rows[k])) same = static_cast<int>(k);
    if (same < 0) {
      keep_rows.push_back(i);
    } else {  // intersect the bounds into the kept row
      q.lower[keep_rows[same]] = std::max(q.lower[keep_rows[same]], p.lower[i]);
      q.upper[keep_rows[same]] = std::min(q.upper[keep_rows[same]], p.upper[i]);
    }
  }
  Qp out = q;
  out.C.resize(keep_eq.size(), p.C.cols());
  out.d.resize(keep_eq.size());
  for (size_t k = 0; k < keep_eq.size(); ++k) {
    out.C.row(k) = p.C.row(keep_eq[k]);
    out.d[k] = p.d[keep_eq[k]];
  }
  out.A.resize(keep_rows.size(), p.A.cols());
  out.lower.resize(keep_rows.size());
  out.upper.resize(keep_rows.size());
  for (size_t k = 0; k < keep_rows.size(); ++k) {
    out.A.row(k) = p.A.row(keep_rows[k]);
    out.lower[k] = q.lower[keep_rows[k]];
    out.upper[k] = q.upper[keep_rows[k]];
  }
  return out;
}

class RandomQp : public ::testing::TestWithParam<Kind> {};

TEST_P(RandomQp, MatchesIpoptAndSatisfiesKkt) {
  std::mt19937 rng(1000 + static_cast<int>(GetParam()));
  int compared = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 10 + (trial * 7) % 71;  // 10 … 80
    const Qp p = randomQp(rng, n, GetParam());
    DenseQp qp(n, static_cast<int>(p.C.rows()), static_cast<int>(p.A.rows()));
    const QpStatus st = solve(qp, p);
    ASSERT_TRUE(hasSolution(st)) << toString(st) << " n=" << n << " trial " << trial;
    if (GetParam() == Kind::kDegenerate && p.C.rows() >= 2) {
      EXPECT_EQ(st, QpStatus::kRedundantEqualities);
    }
    EXPECT_LE(kktError(p, qp), 1e-8) << "n=" << n << " trial " << trial;
    const Qp o = withoutRepeatedRows(p);
    const auto ref = test::solveQpWithIpopt(o.G, o.g, o.C, o.d, o.A, o.lower, o.upper, o.lb, o.ub);
    ASSERT_TRUE(ref.solved) << "Ipopt failed, n=" << n;
    const double err = (qp.x() - ref.x).norm() / (1.0 + ref.x.norm());
    const auto f = [&](const Eigen::VectorXd& x) { return 0.5 * x.dot(p.G * x) + p.g.dot(x); };
    EXPECT_LE(err, 1e-6) << "n=" << n << " trial " << trial << " active " << qp.activeCount()
                         << " f_ours " << f(qp.x()) << " f_ipopt " << f(ref.x) << " ipopt viol "
                         << std::max((p.A * ref.x - p.upper).maxCoeff(),
                                     (p.lower - p.A * ref.x).maxCoeff());
    ++compared;
  }
  EXPECT_EQ(compared, 24);
}

std::string kindName(const ::testing::TestParamInfo<Kind>& info) {
  switch (info.param) {
    case Kind::kWellConditioned:
      return "WellConditioned";
    case Kind::kIllConditioned:
      return "IllConditioned";
    case Kind::kDegenerate:
      return "Degenerate";
  }
  return "?";
}

INSTANTIATE_TEST_SUITE_P(Kinds, RandomQp,
                         ::testing::Values(Kind::kWellConditioned, Kind::kIllConditioned,
                                           Kind::kDegenerate),
                         kindName);

TEST(DenseQp, RandomInfeasibleProblemsAreReportedInfeasible) {
  std::mt19937 rng(77);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 10 + trial * 3;
    Qp p = randomQp(rng, n, Kind::kWellConditioned);
    // Hide a contradiction: a positive combination of two rows bounded below beyond what the
    // two rows allow together.
    const int i = trial % (static_cast<int>(p.A.rows()) - 1);
    p.upper[i] = p.A.row(i).dot(Eigen::VectorXd::Zero(n)) + 1.0;
    p.upper[i + 1] = 1.0;
    p.lower[i] = -kInf;
    p.lower[i + 1] = -kInf;
    Eigen::MatrixXd A(p.A.rows() + 1, n);
    A << p.A, p.A.row(i) + p.A.row(i + 1);
    Eigen::VectorXd lo(A.rows()), up(A.rows());
    lo << p.lower, 2.5;  // a_i x + a_{i+1} x ≥ 2.5 but each ≤ 1
    up << p.upper, kInf;
    p.A = A;
    p.lower = lo;
    p.upper = up;
    DenseQp qp(n, static_cast<int>(p.C.rows()), static_cast<int>(p.A.rows()));
    EXPECT_EQ(solve(qp, p), QpStatus::kInfeasible) << "trial " << trial;
  }
}

TEST(DenseQp, FactoredPathEqualsGPath) {
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  const int n = 30;
  Qp p = randomQp(rng, n, Kind::kWellConditioned);
  // G from a task matrix: G = TᵀT + εI, R from a QR of [T; √εI] (TᵀT never formed there).
  const Eigen::MatrixXd T = Eigen::MatrixXd::NullaryExpr(12, n, [&] { return N(rng); });
  const double eps = 1e-3;
  Eigen::MatrixXd S(12 + n, n);
  S << T, std::sqrt(eps) * Eigen::MatrixXd::Identity(n, n);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(S);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  p.G = T.transpose() * T + eps * Eigen::MatrixXd::Identity(n, n);
  DenseQp a(n, static_cast<int>(p.C.rows()), static_cast<int>(p.A.rows()));
  DenseQp b(n, static_cast<int>(p.C.rows()), static_cast<int>(p.A.rows()));
  ASSERT_TRUE(hasSolution(solve(a, p)));
  ASSERT_TRUE(hasSolution(b.solveFactored(R, p.g, p.C, p.d, p.A, p.lower, p.upper, p.lb, p.ub)));
  EXPECT_LE((a.x() - b.x()).norm(), 1e-9 * (1.0 + a.x().norm()));
  EXPECT_NEAR(a.objective(), b.objective(), 1e-9 * (1.0 + std::abs(a.objective())));
}

TEST(DenseQp, WarmStartGivesTheSameSolutionInFewerIterations) {
  std::mt19937 rng(9);
  const int n = 41;
  Qp p = randomQp(rng, n, Kind::kWellConditioned);
  DenseQp cold(n, static_cast<int>(p.C.rows()), static_cast<int>(p.A.rows()));
  DenseQp warm(n, static_cast<int>(p.C.rows()), static_cast<int>(p.A.rows()));
  warm.setWarmStart(true);
  ASSERT_TRUE(hasSolution(solve(warm, p)));
  int cold_iterations = 0, warm_iterations = 0;
  std::normal_distribution<double> N(0.0, 1e-3);
  for (int tick = 0; tick < 10; ++tick) {  // slowly varying data, as tick to tick in the WBC
    for (int i = 0; i < n; ++i) p.g[i] += N(rng);
    ASSERT_TRUE(hasSolution(solve(cold, p)));
    ASSERT_TRUE(hasSolution(solve(warm, p)));
    EXPECT_LE((cold.x() - warm.x()).norm(), 1e-9 * (1.0 + cold.x().norm()));
    EXPECT_LE(kktError(p, warm), 1e-8);
    cold_iterations += cold.iterations();
    warm_iterations += warm.iterations();
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(DenseQp, WarmStartReleasesARememberedRowThatNoLongerHolds) {
  // x₁ ≥ −1 is active under a pull to −5; then the pull reverses to +5. On the remembered face
  // x = (−1, 0) nothing is violated, yet its multiplier is −6: only releasing it gives (5, 0).
  Qp p(2);
  p.A = Eigen::RowVector2d(1, 0);
  p.lower = Eigen::VectorXd::Constant(1, -1.0);
  p.upper = Eigen::VectorXd::Constant(1, kInf);
  p.g << 5, 0;
  DenseQp qp(2, 0, 1);
  qp.setWarmStart(true);
  ASSERT_EQ(solve(qp, p), QpStatus::kOptimal);
  EXPECT_NEAR(qp.x()[0], -1.0, 1e-14);
  p.g << -5, 0;
  ASSERT_EQ(solve(qp, p), QpStatus::kOptimal);
  EXPECT_NEAR(qp.x()[0], 5.0, 1e-14);
  EXPECT_EQ(qp.rowMultipliers()[0], 0.0);
}

TEST(DenseQp, WarmStartFromAWrongActiveSetStillFindsTheOptimum) {
  // Same shape, unrelated data: the remembered active set is mostly wrong, so the warm start
  // must release the rows whose multipliers come out negative.
  std::mt19937 rng(13);
  int released = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 20 + trial;
    const Qp first = randomQp(rng, n, Kind::kWellConditioned);
    Qp second = randomQp(rng, n, Kind::kWellConditioned);
    second.g = -second.g;  // pull towards the opposite side
    DenseQp warm(n, static_cast<int>(first.C.rows()), static_cast<int>(first.A.rows()));
    DenseQp cold(n, static_cast<int>(first.C.rows()), static_cast<int>(first.A.rows()));
    warm.setWarmStart(true);
    ASSERT_TRUE(hasSolution(solve(warm, first)));
    const int remembered = warm.activeCount();
    ASSERT_TRUE(hasSolution(solve(warm, second)));
    ASSERT_TRUE(hasSolution(solve(cold, second)));
    EXPECT_LE(kktError(second, warm), 1e-8) << "trial " << trial;
    EXPECT_LE((warm.x() - cold.x()).norm(), 1e-9 * (1.0 + cold.x().norm())) << "trial " << trial;
    released += remembered > 0;
  }
  EXPECT_GT(released, 10);
}

}  // namespace
}  // namespace walkex::control
