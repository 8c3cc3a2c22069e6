// The NLP layer on Hock–Schittkowski problem 71 (closed-form optimum known), split into the
// layer's components; Ipopt's derivative checker passes the right Jacobians and catches a wrong
// one; a component declaring a nonzero outside its block is refused.
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dense_hessian.hpp"
#include "walkex/plan/nlp/ipopt_solver.hpp"

namespace walkex::plan::nlp {
namespace {

/// Which second derivatives HS71's pieces give: none (a limited-memory Hessian's problem), the
/// right ones, or a Product's that are not numbers (a Newton phase that cannot go on).
enum class Hessians { kNone, kExact, kPoisoned };

/// g0 = x0 x1 x2 x3 ≥ 25.
class Product : public ConstraintSet {
 public:
  explicit Product(double jacobian_error = 0.0, Hessians h = Hessians::kNone)
      : ConstraintSet("product"), error_(jacobian_error), hessians_(h) {}
  bool hasHessian() const override { return hessians_ != Hessians::kNone; }
  void hessianStructure(const std::vector<VariableSet>&,
                        std::vector<std::pair<int, int>>& e) const override {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < i; ++j) e.emplace_back(i, j);
  }
  void hessianValues(const Variables& x, const double* lambda, double* v) const override {
    const auto s = x.segment(0);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < i; ++j)
        *v++ =
            hessians_ == Hessians::kPoisoned ? std::nan("") : lambda[0] * s.prod() / (s[i] * s[j]);
  }
  int rows() const override { return 1; }
  void bounds(Eigen::Ref<Eigen::VectorXd> lo, Eigen::Ref<Eigen::VectorXd> hi) const override {
    lo[0] = 25.0;
    hi[0] = kInfinity;
  }
  void jacobianStructure(const std::vector<VariableSet>&, std::vector<Nonzero>& nz) const override {
    for (int i = 0; i < 4; ++i) nz.push_back({0, 0, i});
  }
  void evaluate(const Variables& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g[0] = x.segment(0).prod();
  }
  void jacobian(const Variables& x, double* v) const override {
    const auto s = x.segment(0);
    for (int i = 0; i < 4; ++i) v[i] = s.prod() / s[i];
    v[2] *= 1.0 + error_;
  }

 private:
  double error_;
  Hessians hessians_;
};

/// g0 = Σ x_i² = 40 (or within [lower, upper], under another name).
class Sphere : public ConstraintSet {
 public:
  explicit Sphere(Hessians h = Hessians::kNone, std::string name = "sphere", double lower = 40.0,
                  double upper = 40.0)
      : ConstraintSet(std::move(name)), hessians_(h), lower_(lower), upper_(upper) {}
  bool hasHessian() const override { return hessians_ != Hessians::kNone; }
  void hessianStructure(const std::vector<VariableSet>&,
                        std::vector<std::pair<int, int>>& e) const override {
    for (int i = 0; i < 4; ++i) e.emplace_back(i, i);
  }
  void hessianValues(const Variables&, const double* lambda, double* v) const override {
    std::fill(v, v + 4, hessians_ == Hessians::kPoisoned ? std::nan("") : 2.0 * lambda[0]);
  }
  int rows() const override { return 1; }
  void bounds(Eigen::Ref<Eigen::VectorXd> lo, Eigen::Ref<Eigen::VectorXd> hi) const override {
    lo[0] = lower_;
    hi[0] = upper_;
  }
  void jacobianStructure(const std::vector<VariableSet>&, std::vector<Nonzero>& nz) const override {
    for (int i = 0; i < 4; ++i) nz.push_back({0, 0, i});
  }
  void evaluate(const Variables& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g[0] = x.segment(0).squaredNorm();
  }
  void jacobian(const Variables& x, double* v) const override {
    for (int i = 0; i < 4; ++i) v[i] = 2.0 * x.segment(0)[i];
  }

 private:
  Hessians hessians_;
  double lower_, upper_;
};

/// f = x0 x3 (x0 + x1 + x2) + x2.
class Hs71Cost : public CostTerm {
 public:
  explicit Hs71Cost(Hessians h = Hessians::kNone) : CostTerm("hs71"), hessians_(h) {}
  bool hasHessian() const override { return hessians_ != Hessians::kNone; }
  void hessianStructure(const std::vector<VariableSet>&,
                        std::vector<std::pair<int, int>>& e) const override {
    e = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2}};
  }
  void hessianValues(const Variables& v, double* h) const override {
    const auto x = v.segment(0);
    const double values[6] = {2 * x[3], x[3], x[3], 2 * x[0] + x[1] + x[2], x[0], x[0]};
    std::copy(values, values + 6, h);
  }
  double evaluate(const Variables& v) const override {
    const auto x = v.segment(0);
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  void addGradient(const Variables& v, Eigen::Ref<Eigen::VectorXd> g) const override {
    const auto x = v.segment(0);
    g[0] += x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] += x[0] * x[3];
    g[2] += x[0] * x[3] + 1.0;
    g[3] += x[0] * (x[0] + x[1] + x[2]);
  }

 private:
  Hessians hessians_;
};

Problem hs71(double jacobian_error = 0.0, Hessians h = Hessians::kNone) {
  Problem p;
  VariableSet x("x", 4);
  x.values << 1, 5, 5, 1;
  x.lower.setConstant(1.0);
  x.upper.setConstant(5.0);
  p.addVariables(x);
  p.addConstraints(std::make_unique<Product>(jacobian_error, h));
  p.addConstraints(std::make_unique<Sphere>(h == Hessians::kNone ? h : Hessians::kExact));
  p.addCost(std::make_unique<Hs71Cost>(h == Hessians::kNone ? h : Hessians::kExact));
  return p;
}

const Eigen::Vector4d kHs71Optimum(1.0, 4.7429994, 3.8211503, 1.3794082);

TEST(Nlp, SolvesHs71ToItsKnownOptimum) {
  Problem p = hs71();
  const SolveReport r = solve(p);
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_EQ(r.status, "Solve_Succeeded");
  EXPECT_LT((p.variableSets()[0].values - kHs71Optimum).norm(), 1e-5);
  EXPECT_NEAR(r.final_cost, 17.0140173, 1e-5);
  EXPECT_LT(r.max_constraint_violation, 1e-6);
  EXPECT_GT(r.iterations, 3);
}

TEST(Nlp, WarmStartFromTheSolutionNeedsFewIterations) {
  Problem p = hs71();
  const SolveReport cold = solve(p);
  const SolveReport warm = solve(p);  // the sets now hold the solution
  ASSERT_TRUE(warm.success);
  EXPECT_LT(warm.iterations, cold.iterations);
}

TEST(Nlp, TheNewtonFinishGoesOnFromTheLimitedMemoryIterateToTheSameOptimum) {
  Problem p = hs71(0.0, Hessians::kExact);
  IpoptOptions o;
  o.newton_after = 3;
  std::vector<int> seen;
  const SolveReport r = solve(p, o, [&](const Progress& q) { seen.push_back(q.iteration); });
  ASSERT_TRUE(r.success) << r.status << " (" << r.phases << ")";
  EXPECT_LT((p.variableSets()[0].values - kHs71Optimum).norm(), 1e-5);
  EXPECT_GT(r.newton_iterations, 0);
  EXPECT_EQ(r.iterations, 3 + r.newton_iterations);
  EXPECT_EQ(r.phases.rfind("limited-memory/mumps 3 Maximum_Iterations_Exceeded; exact/mumps ", 0),
            0u)
      << r.phases;
  // The Newton phase's iterations are numbered on from the first phase's.
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), r.iterations);
  // A solve that converges within newton_after never needs the second phase.
  Problem q = hs71(0.0, Hessians::kExact);
  o.newton_after = 100;
  const SolveReport one = solve(q, o);
  ASSERT_TRUE(one.success) << one.status;
  EXPECT_EQ(one.newton_iterations, 0);
  EXPECT_EQ(one.phases.find(';'), std::string::npos) << one.phases;
}

TEST(
    Nlp,
    AConstraintSetsCurvatureLeftOutOfTheExactHessianLeavesItsEntriesOutAndAnInactiveOnesTheOptimum) {
  // IpoptOptions::hessian_without / Problem::setHessianWithout: a set's curvature and its entries
  // out of the Hessian Ipopt is given.
  Problem p = hs71(0.0, Hessians::kExact);
  p.setHessianWithConstraints(true);
  // The cost's 6 entries and the sphere's 4 share x0x0: 9; the product's adds x2x1: 10.
  EXPECT_EQ(p.hessianNonzeros(), 10);
  p.setHessianWithout({"product"});
  EXPECT_EQ(p.hessianNonzeros(), 9);
  p.setHessianWithout({});
  EXPECT_EQ(p.hessianNonzeros(), 10);
  // With an inactive row added (Σ x² ≤ 100; 40 at the optimum) whose second derivatives are not
  // numbers: left out, the same optimum, every iteration with the (otherwise) exact Hessian; in,
  // they reach Ipopt and the solve fails. A name no set has is ignored: an optional set that is
  // off.
  const auto withOuter = [] {
    Problem q = hs71(0.0, Hessians::kExact);
    q.addConstraints(std::make_unique<Sphere>(Hessians::kPoisoned, "outer", -kInfinity, 100.0));
    return q;
  };
  Problem q = withOuter();
  IpoptOptions o;
  o.hessian = "exact";
  o.hessian_without = {"outer", "no_such_set"};
  const SolveReport r = solve(q, o);
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_EQ(r.newton_iterations, r.iterations);
  EXPECT_LT((q.variableSets()[0].values - kHs71Optimum).norm(), 1e-5);
  Problem in = withOuter();
  o.hessian_without.clear();
  EXPECT_FALSE(solve(in, o).success);
}

TEST(Nlp, APrimalDualStartFromTheOptimumTakesFewerIterationsThanAPrimalOne) {
  Problem p = hs71(0.0, Hessians::kExact);
  const SolveReport cold = solve(p);
  ASSERT_TRUE(cold.success) << cold.status;
  ASSERT_TRUE(cold.duals.fit(4, 2));
  EXPECT_GT(std::abs(cold.duals.constraints[0]),
            0.1);                       // both constraints are active at the optimum
  const SolveReport primal = solve(p);  // from the optimum's values alone
  const SolveReport both = solve(p, {}, {}, &cold.duals);
  ASSERT_TRUE(primal.success && both.success) << primal.status << ", " << both.status;
  RecordProperty("primal_iterations", std::to_string(primal.iterations));
  RecordProperty("primal_dual_iterations", std::to_string(both.iterations));
  EXPECT_LT(both.iterations, primal.iterations);
  EXPECT_LT((p.variableSets()[0].values - kHs71Optimum).norm(), 1e-5);
  // With the Newton finish a primal-dual start goes straight to the Newton phase.
  IpoptOptions o;
  o.newton_after = 50;
  const SolveReport newton = solve(p, o, {}, &cold.duals);
  ASSERT_TRUE(newton.success) << newton.status;
  EXPECT_EQ(newton.phases.rfind("exact/mumps ", 0), 0u) << newton.phases;
  EXPECT_EQ(newton.newton_iterations, newton.iterations);
}

TEST(Nlp, MultipliersOfAnotherProblemAndANewtonFinishWithoutHessiansAreRefused) {
  Problem p = hs71(0.0, Hessians::kExact);
  Duals other{Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(2)};
  try {
    solve(p, {}, {}, &other);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(),
                ::testing::HasSubstr("of 3 variables and 2 constraints; the problem has 4 and 2"));
  }
  Problem bare = hs71();
  IpoptOptions o;
  o.newton_after = 2;
  EXPECT_THROW(solve(bare, o), std::invalid_argument);  // no Hessians to finish with
  o.hessian = "exact";
  EXPECT_THROW(solve(p, o), std::invalid_argument);  // nothing limited-memory to finish
}

TEST(Nlp, AFailedNewtonPhaseIsFollowedByTheLimitedMemoryMethodFromWhereItStarted) {
  Problem p = hs71(0.0, Hessians::kPoisoned);
  IpoptOptions o;
  o.newton_after = 3;
  const SolveReport r = solve(p, o);
  ASSERT_TRUE(r.success) << r.status << " (" << r.phases << ")";
  EXPECT_LT((p.variableSets()[0].values - kHs71Optimum).norm(), 1e-5);
  // Three runs: limited-memory, the Newton phase that failed, limited-memory again.
  EXPECT_EQ(std::count(r.phases.begin(), r.phases.end(), ';'), 2) << r.phases;
  EXPECT_NE(r.phases.find("; limited-memory/mumps "), std::string::npos) << r.phases;
  RecordProperty("phases", r.phases);
}

TEST(Nlp, ProgressIsReportedAfterEveryIteration) {
  Problem p = hs71();
  std::vector<Progress> seen;
  const SolveReport r = solve(p, {}, [&](const Progress& q) { seen.push_back(q); });
  ASSERT_TRUE(r.success) << r.status;
  ASSERT_EQ(static_cast<int>(seen.size()), r.iterations + 1);  // iteration 0 is the start
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i].iteration, static_cast<int>(i));
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i].seconds, seen[i - 1].seconds);
  EXPECT_NEAR(seen.back().cost, r.final_cost, 1e-9);
  EXPECT_LT(seen.back().constraint_violation, 1e-6);
  EXPECT_GT(seen.front().constraint_violation, 1.0);  // HS71's start is far from its constraints
}

TEST(Nlp, TheAlgorithmsChoicesReachIpoptAndOneItDoesNotKnowIsAnError) {
  for (const char* aug : {"sherman-morrison", "extended"}) {
    Problem p = hs71();
    IpoptOptions o;
    o.limited_memory_aug_solver = aug;
    o.mu_oracle = "loqo";
    o.alpha_for_y = "full";
    o.mumps_ordering = "amd";
    o.jacobian_regularization = "always";
    o.min_refinement_steps = 0;
    const SolveReport r = solve(p, o);
    EXPECT_TRUE(r.success) << aug << ": " << r.status;
    EXPECT_NEAR(r.final_cost, 17.0140173, 1e-5) << aug;
  }
  for (const auto& [field, bad, said] :
       std::vector<std::tuple<std::string IpoptOptions::*, const char*, const char*>>{
           {&IpoptOptions::mumps_ordering, "given", "nlp: mumps_ordering: no ordering 'given'"},
           {&IpoptOptions::jacobian_regularization, "sometimes",
            "nlp: jacobian_regularization: expected always or when-singular, got 'sometimes'"}}) {
    Problem p = hs71();
    IpoptOptions o;
    o.*field = bad;
    try {
      solve(p, o);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(), said);
    }
  }
  {
    Problem q = hs71();
    IpoptOptions bad;
    bad.min_refinement_steps = -1;
    EXPECT_THROW(solve(q, bad), std::invalid_argument);
  }
  Problem p = hs71();
  IpoptOptions o;
  o.limited_memory_aug_solver = "woodbury";
  EXPECT_THROW(
      {
        try {
          solve(p, o);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "nlp: Ipopt has no limited_memory_aug_solver 'woodbury'");
          throw;
        }
      },
      std::invalid_argument);
  o = {};
  o.mu_oracle = "fast";
  EXPECT_THROW(solve(p, o), std::invalid_argument);
}

/// The first δ_x Ipopt's inertia correction added to HS71's exact Hessian (0: none needed).
/// The report counts the regularized iterations progress saw.
double firstRegularization(const IpoptOptions& o) {
  Problem p = hs71(0.0, Hessians::kExact);
  double first = 0.0;
  int regularized = 0;
  const SolveReport r = solve(p, o, [&](const Progress& q) {
    if (first == 0.0) first = q.regularization;
    if (q.regularization > 0.0) ++regularized;
  });
  EXPECT_TRUE(r.success) << r.status;
  EXPECT_NEAR(r.final_cost, 17.0140173, 1e-5);
  EXPECT_EQ(r.regularized_iterations, regularized);
  EXPECT_GT(regularized, 0);
  return first;
}

/// Whether v is `first`·`factor`^k for a whole k ≥ 0.
bool onTheLadder(double v, double first, double factor) {
  const double k = std::log(v / first) / std::log(factor);
  return k > -1e-9 && std::abs(k - std::round(k)) < 1e-9;
}

TEST(Nlp, TheNewtonPhasesRegularizationReachesIpoptsInertiaCorrection) {
  IpoptOptions o;
  o.hessian = "exact";
  const double ipopts = firstRegularization(o);
  ASSERT_GT(ipopts, 0.0) << "HS71's start needs no inertia correction: nothing to see";
  EXPECT_TRUE(onTheLadder(ipopts, 1e-4, 100.0)) << ipopts;  // Ipopt's: 1e-4, then ×100
  // A ladder with no rung in common with Ipopt's: 0.02, 0.06, 0.18, …
  o.hessian_perturbation_first = 0.02;
  o.hessian_perturbation_increase = 3.0;
  const double ours = firstRegularization(o);
  EXPECT_TRUE(onTheLadder(ours, 0.02, 3.0)) << ours;
  EXPECT_FALSE(onTheLadder(ours, 1e-4, 100.0)) << ours;
  // Not Ipopt's to take: a factor that does not increase.
  o.hessian_perturbation_increase = 0.5;
  Problem p = hs71(0.0, Hessians::kExact);
  try {
    solve(p, o);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("nlp: Ipopt refuses perturb_inc_fact_first 0.5"));
  }
}

TEST(Nlp, TheCarriedInertiaCorrectionIsAThirdOfTheLastAndCountsAsRegularized) {
  // HS71's exact Hessian needs δ_x for its first steps. Carried over, a step after a regularized
  // one starts from a third of its δ (what Ipopt spares is the drive's to show: planner_test), to
  // the same optimum; off by default.
  IpoptOptions o;
  o.hessian = "exact";
  const auto run = [&](double carry_until, std::vector<Progress>& seen) {
    o.hessian_regularization_carry_until = carry_until;
    Problem p = hs71(0.0, Hessians::kExact);
    const SolveReport r = solve(p, o, [&](const Progress& q) { seen.push_back(q); });
    EXPECT_TRUE(r.success) << r.status;
    EXPECT_NEAR(r.final_cost, 17.0140173, 1e-5);
    int regularized = 0;
    for (const Progress& q : seen) regularized += q.regularization > 0.0 ? 1 : 0;
    EXPECT_EQ(r.regularized_iterations, regularized);
  };
  std::vector<Progress> plain, carried;
  run(0.0, plain);
  run(1e-8, carried);
  for (const Progress& q : plain) EXPECT_EQ(q.carried, 0.0);
  int steps = 0;
  for (size_t i = 1; i < carried.size(); ++i) {
    const double expected = carried[i - 1].regularization / 3.0;
    EXPECT_NEAR(carried[i].carried, expected >= 1e-8 ? expected : 0.0, 1e-15 * expected)
        << "iteration " << i;
    steps += carried[i].carried > 0.0 ? 1 : 0;
  }
  EXPECT_GT(steps, 0);
}

TEST(Nlp, TheHessiansDiagonalTakesADeltaOnEveryVariable) {
  Problem p = hs71(0.0, Hessians::kExact);
  p.setHessianWithConstraints(true);
  const auto dense = [&](double delta) {
    Eigen::VectorXd x(p.variableCount());
    p.start(x);
    return test::denseHessian(p, x, 1.0, Eigen::VectorXd::Constant(p.constraintCount(), 0.7),
                              delta);
  };
  const Eigen::MatrixXd plain = dense(0.0);
  EXPECT_THROW(dense(0.5), std::logic_error);  // no room declared for it
  p.setHessianDiagonal(true);
  const Eigen::MatrixXd shifted = dense(0.5);
  EXPECT_LT((shifted - plain - 0.5 * Eigen::MatrixXd::Identity(4, 4)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Nlp, DerivativeCheckerPassesTheRightJacobiansAndCatchesAWrongOne) {
  IpoptOptions o;
  o.derivative_test = true;
  Problem right = hs71();
  const SolveReport ok = solve(right, o);
  EXPECT_EQ(ok.derivative_errors, 0) << ok.derivative_report;
  Problem wrong = hs71(0.01);  // one entry 1 % off
  const SolveReport bad = solve(wrong, o);
  EXPECT_EQ(bad.derivative_errors, 1);
  EXPECT_THAT(bad.derivative_report, ::testing::HasSubstr("jac_g [    0,    2]"));
}

class OutsideItsBlock : public Sphere {
 public:
  void jacobianStructure(const std::vector<VariableSet>&, std::vector<Nonzero>& nz) const override {
    nz.push_back({0, 0, 4});
  }
};

TEST(Nlp, ANonzeroOutsideTheBlockIsRefused) {
  Problem p = hs71();
  p.addConstraints(std::make_unique<OutsideItsBlock>());
  EXPECT_THROW(p.jacobianNonzeros(), std::logic_error);
  VariableSet dup("x", 2);
  EXPECT_THROW(p.addVariables(dup), std::invalid_argument);
}

}  // namespace
}  // namespace walkex::plan::nlp
