// The normal-equations KKT solver through the MA27 interface Ipopt calls (its exported ma27ad_,
// ma27bd_, ma27cd_ forward to what LSL_setMA27 installed), against a dense solve of the same K
// (Eigen's full-pivoting LU): solutions, the inertia it reports, free pairs, a singular K, a
// wrong inertia, refused structures; then Ipopt solving with it, and the planner's drive.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <coin/HSLLoader.h>
#include <Eigen/Dense>

#include "squared_distance.hpp"
#include "walkex/plan/nlp/ipopt_solver.hpp"
#include "walkex/plan/nlp/normal_equations.hpp"

extern "C" {
void ma27ad_(ipfint* N, ipfint* NZ, const ipfint* IRN, const ipfint* ICN, ipfint* IW, ipfint* LIW,
             ipfint* IKEEP, ipfint* IW1, ipfint* NSTEPS, ipfint* IFLAG, ipfint* ICNTL, double* CNTL,
             ipfint* INFO, double* OPS);
void ma27bd_(ipfint* N, ipfint* NZ, const ipfint* IRN, const ipfint* ICN, double* A, ipfint* LA,
             ipfint* IW, ipfint* LIW, ipfint* IKEEP, ipfint* NSTEPS, ipfint* MAXFRT, ipfint* IW1,
             ipfint* ICNTL, double* CNTL, ipfint* INFO);
void ma27cd_(ipfint* N, double* A, ipfint* LA, ipfint* IW, ipfint* LIW, double* W, ipfint* MAXFRT,
             double* RHS, ipfint* IW1, ipfint* NSTEPS, ipfint* ICNTL, double* CNTL);
}

namespace walkex::plan::nlp {
namespace {

// A KKT matrix as Ipopt hands it over: 1-based triplets of the lower triangle, primal rows first.
struct Triplets {
  int n = 0;
  std::vector<ipfint> irn, jcn;
  std::vector<double> a;
  void add(int i, int j, double v) {  // 0-based, any triangle
    irn.push_back(std::max(i, j) + 1);
    jcn.push_back(std::min(i, j) + 1);
    a.push_back(v);
  }
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t k = 0; k < a.size(); ++k) {
      const int i = irn[k] - 1, j = jcn[k] - 1;
      K(i, j) += a[k];
      if (i != j) K(j, i) += a[k];
    }
    return K;
  }
};

// K = [D Bᵀ; B E]: np primal, m dual; B random with about half its entries, one of them given as
// two triplets (Ipopt's sums); the last primal column a slack with one entry.
Triplets randomKkt(int np, int m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 2.0);
  Triplets t;
  t.n = np + m;
  for (int p = 0; p < np; ++p) t.add(p, p, pos(rng));
  for (int r = 0; r < m; ++r) t.add(np + r, np + r, 0.0);  // E = 0 (no regularization)
  for (int r = 0; r < m; ++r)
    for (int p = 0; p < np - 1; ++p)
      if (p == r || u(rng) > 0.0) t.add(np + r, p, u(rng));  // p == r: every row has an entry
  t.add(np + m - 1, np - 1, -1.0);
  t.add(np + 2, 3, 0.25);  // the same entry twice
  t.add(np + 2, 3, 0.5);
  return t;
}

struct Ma27 {
  std::vector<ipfint> iw = std::vector<ipfint>(64), ikeep, iw1, icntl = std::vector<ipfint>(30);
  std::vector<double> cntl = std::vector<double>(5), a;
  ipfint nsteps = 0, maxfrt = 0;
  ipfint info[20] = {};
  bool analyse(Triplets& t) {
    ipfint n = t.n, nz = static_cast<ipfint>(t.a.size()), liw = static_cast<ipfint>(iw.size()),
           iflag = 0;
    ikeep.assign(3 * n, 0);
    iw1.assign(2 * n, 0);
    double ops = 0.0;
    ma27ad_(&n, &nz, t.irn.data(), t.jcn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps,
            &iflag, icntl.data(), cntl.data(), info, &ops);
    return info[0] == 0;
  }
  void factor(Triplets& t) {
    ipfint n = t.n, nz = static_cast<ipfint>(t.a.size()), liw = static_cast<ipfint>(iw.size());
    a = t.a;
    a.resize(std::max<std::size_t>(a.size(), info[4]));
    ipfint la = static_cast<ipfint>(a.size());
    ma27bd_(&n, &nz, t.irn.data(), t.jcn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(),
            &nsteps, &maxfrt, iw1.data(), icntl.data(), cntl.data(), info);
  }
  Eigen::VectorXd solve(const Triplets& t, Eigen::VectorXd rhs) {
    ipfint n = t.n, la = static_cast<ipfint>(a.size()), liw = static_cast<ipfint>(iw.size());
    std::vector<double> w(std::max<ipfint>(maxfrt, 1));
    std::vector<ipfint> iw1b(std::max<ipfint>(nsteps, 1));
    ma27cd_(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, rhs.data(), iw1b.data(), &nsteps,
            icntl.data(), cntl.data());
    return rhs;
  }
};

int negativeEigenvalues(const Eigen::MatrixXd& K) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  return static_cast<int>((ev.array() < 0.0).count());
}

TEST(NormalEquations, SolvesTheKktSystemAndReportsItsInertia) {
  std::mt19937 rng(3);
  const int np = 10, m = 6;
  Triplets t = randomKkt(np, m, rng);
  KktScope scope(m);
  Ma27 s;
  ASSERT_TRUE(s.analyse(t)) << scope.stats().refused;
  s.factor(t);
  ASSERT_EQ(0, s.info[0]);
  const Eigen::MatrixXd K = t.dense();
  EXPECT_EQ(negativeEigenvalues(K), s.info[14]);
  EXPECT_EQ(m, s.info[14]);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd r = Eigen::VectorXd::Random(t.n);
    const Eigen::VectorXd x = s.solve(t, r), oracle = K.fullPivLu().solve(r);
    EXPECT_LT((x - oracle).norm(), 1e-10 * (1.0 + oracle.norm())) << "trial " << trial;
  }
  // New values on the same structure (as every iteration of Ipopt), a regularized dual block.
  for (std::size_t k = 0; k < t.a.size(); ++k)
    if (t.irn[k] == t.jcn[k]) t.a[k] = t.irn[k] <= np ? 1.0 + 0.1 * static_cast<double>(k) : -1e-3;
  s.factor(t);
  ASSERT_EQ(0, s.info[0]);
  const Eigen::VectorXd r = Eigen::VectorXd::Random(t.n);
  EXPECT_LT((s.solve(t, r) - t.dense().fullPivLu().solve(r)).norm(), 1e-10 * (1.0 + r.norm()));
  EXPECT_EQ(2, scope.stats().factorizations);
  EXPECT_EQ(4, scope.stats().solves);
}

TEST(NormalEquations, AFreeSlackIsSolvedExactly) {
  // A row without bounds: its slack has no barrier term, D = 0 there, and one B entry. K is still
  // nonsingular with the usual inertia; a Schur complement through D⁻¹ would divide by zero.
  std::mt19937 rng(4);
  const int np = 10, m = 6;
  Triplets t = randomKkt(np, m, rng);
  t.a[np - 1] = 0.0;  // the slack's diagonal (the first np triplets are D)
  KktScope scope(m);
  Ma27 s;
  ASSERT_TRUE(s.analyse(t));
  s.factor(t);
  ASSERT_EQ(0, s.info[0]);
  const Eigen::MatrixXd K = t.dense();
  EXPECT_EQ(negativeEigenvalues(K), s.info[14]);
  const Eigen::VectorXd r = Eigen::VectorXd::Random(t.n);
  const Eigen::VectorXd oracle = K.fullPivLu().solve(r);
  EXPECT_LT((s.solve(t, r) - oracle).norm(), 1e-10 * (1.0 + oracle.norm()));
  EXPECT_EQ(0, scope.stats().wrong_inertia);
}

TEST(NormalEquations, SaysWhenKIsSingularOrHasTheWrongInertia) {
  std::mt19937 rng(5);
  const int np = 10, m = 6;
  {
    // A dual row without entries (a constraint of fixed variables only) and E = 0 there: singular.
    Triplets t = randomKkt(np, m, rng);
    Triplets u;
    u.n = t.n;
    for (std::size_t k = 0; k < t.a.size(); ++k)
      if (!(t.irn[k] == np + 3 && t.jcn[k] != t.irn[k])) u.add(t.irn[k] - 1, t.jcn[k] - 1, t.a[k]);
    KktScope scope(m);
    Ma27 s;
    ASSERT_TRUE(s.analyse(u));
    s.factor(u);
    EXPECT_EQ(3, s.info[0]);  // MA27's "rank deficient": Ipopt then regularizes E
    EXPECT_EQ(1, scope.stats().singular);
  }
  {
    // A negative primal entry: the Schur complement no longer tells K's inertia, so the solver
    // reports one Ipopt will not accept (it then adds δ to D) rather than a guess. (K's own may be
    // right: here it has m negative eigenvalues.)
    Triplets t = randomKkt(np, m, rng);
    t.a[0] = -0.5;
    KktScope scope(m);
    Ma27 s;
    ASSERT_TRUE(s.analyse(t));
    s.factor(t);
    EXPECT_EQ(0, s.info[0]);
    EXPECT_EQ(m + 1, s.info[14]);
    EXPECT_EQ(1, scope.stats().wrong_inertia);
    EXPECT_EQ(0, scope.stats().factorizations);  // no Cholesky attempted
  }
}

TEST(NormalEquations, RefusesASystemItCannotSolve) {
  std::mt19937 rng(6);
  const int np = 10, m = 6;
  {
    Triplets t = randomKkt(np, m, rng);
    t.add(1, 2, 0.3);  // a Hessian that is not diagonal
    KktScope scope(m);
    Ma27 s;
    EXPECT_FALSE(s.analyse(t));
    EXPECT_NE(std::string(scope.stats().refused).find("primal block"), std::string::npos)
        << scope.stats().refused;
  }
  {
    Triplets t = randomKkt(np, m, rng);
    t.add(np + 1, np + 2, 0.3);
    KktScope scope(m);
    Ma27 s;
    EXPECT_FALSE(s.analyse(t));
    EXPECT_NE(std::string(scope.stats().refused).find("dual block"), std::string::npos);
  }
  {
    Triplets t = randomKkt(np, m, rng);
    Ma27 s;  // no scope: which rows are dual is not known
    EXPECT_FALSE(s.analyse(t));
  }
}

// Rows of a small NLP: x0 + x1 + x2 = 1; x0 − x3 ≥ 0.2; x1 x2 without bounds (a free row, as a
// swinging wheel's rolling rows are); and x4 = 0.3, a row of the fixed variable alone (its
// Jacobian row is empty once Ipopt takes x4 out: a singular K unless regularized).
class SmallRows : public ConstraintSet {
 public:
  SmallRows() : ConstraintSet("small") {}
  int rows() const override { return 4; }
  void bounds(Eigen::Ref<Eigen::VectorXd> lo, Eigen::Ref<Eigen::VectorXd> hi) const override {
    lo << 1.0, 0.2, -kInfinity, 0.3;
    hi << 1.0, kInfinity, kInfinity, 0.3;
  }
  void jacobianStructure(const std::vector<VariableSet>&, std::vector<Nonzero>& nz) const override {
    for (int i = 0; i < 3; ++i) nz.push_back({0, 0, i});
    nz.push_back({1, 0, 0});
    nz.push_back({1, 0, 3});
    nz.push_back({2, 0, 1});
    nz.push_back({2, 0, 2});
    nz.push_back({3, 0, 4});
  }
  void evaluate(const Variables& v, Eigen::Ref<Eigen::VectorXd> g) const override {
    const auto x = v.segment(0);
    g << x[0] + x[1] + x[2], x[0] - x[3], x[1] * x[2], x[4];
  }
  void jacobian(const Variables& v, double* d) const override {
    const auto x = v.segment(0);
    const double values[] = {1, 1, 1, 1, -1, x[2], x[1], 1};
    std::copy(values, values + 8, d);
  }
};

Problem smallProblem() {
  Problem p;
  VariableSet x("x", 5);
  x.values.setConstant(0.5);
  x.values[4] = 0.3;
  x.lower << 0.0, 0.0, 0.0, 0.0, 0.3;
  x.upper << 1.0, 1.0, 1.0, 1.0, 0.3;
  p.addVariables(x);
  p.addConstraints(std::make_unique<SmallRows>());
  p.addCost(std::make_unique<test::SquaredDistance>(
      (Eigen::VectorXd(5) << 0.1, 0.8, 0.7, 0.4, 0.3).finished()));
  return p;
}

TEST(NormalEquations, IpoptSolvesWithItToTheOptimumItReachesWithMumps) {
  IpoptOptions mumps;
  mumps.tolerance = 1e-9;
  IpoptOptions ours = mumps;
  ours.linear_solver = "normal-equations";
  Problem a = smallProblem(), b = smallProblem();
  const SolveReport ra = solve(a, mumps), rb = solve(b, ours);
  ASSERT_TRUE(ra.success && rb.success) << ra.status << " / " << rb.status;
  EXPECT_EQ(rb.status, "Solve_Succeeded");
  EXPECT_LT((a.variableSets()[0].values - b.variableSets()[0].values).norm(), 1e-7);
  EXPECT_NEAR(ra.final_cost, rb.final_cost, 1e-9);
  EXPECT_LT(ra.linear_solver_s, 0.0);  // not seen through MUMPS
  EXPECT_GT(rb.linear_solver_s, 0.0);
  EXPECT_GE(rb.kkt.factorizations, rb.iterations);
  EXPECT_GT(rb.kkt.solves, rb.kkt.factorizations);
  EXPECT_EQ(1, rb.kkt.most_free_pairs);  // the row without bounds
  EXPECT_GE(rb.kkt.singular, 1);         // the fixed variable's row, before Ipopt regularizes
  EXPECT_EQ(0, rb.kkt.wrong_inertia);
  RecordProperty("mumps_iterations", std::to_string(ra.iterations));
  RecordProperty("normal_equations_iterations", std::to_string(rb.iterations));
}

TEST(NormalEquations, IsRefusedWhereThePrimalBlockIsNotDiagonal) {
  IpoptOptions o;
  o.linear_solver = "normal-equations";
  o.limited_memory_aug_solver = "extended";  // the L-BFGS term's rows inside K
  Problem p = smallProblem();
  const auto refusal = [&] {
    try {
      solve(p, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(refusal().find("normal-equations needs"), std::string::npos) << refusal();
  o.limited_memory_aug_solver = "sherman-morrison";
  o.hessian = "exact";  // the Lagrangian's Hessian: not diagonal
  EXPECT_NE(refusal().find("normal-equations needs"), std::string::npos) << refusal();
}

}  // namespace
}  // namespace walkex::plan::nlp
