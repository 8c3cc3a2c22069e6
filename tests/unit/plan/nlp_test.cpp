// The NLP layer on Hock–Schittkowski problem 71 (closed-form optimum known), split into the
// layer's components; Ipopt's derivative checker passes the right Jacobians and catches a wrong
// one; a component declaring a nonzero outside its block is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/plan/nlp/ipopt_solver.hpp"

namespace walkex::plan::nlp {
namespace {

/// g0 = x0 x1 x2 x3 ≥ 25.
class Product : public ConstraintSet {
 public:
  explicit Product(double jacobian_error = 0.0) : ConstraintSet("product"), error_(jacobian_error) {}
  int rows() const override { return 1; }
  void bounds(Eigen::Ref<Eigen::VectorXd> lo, Eigen::Ref<Eigen::VectorXd> hi) const override {
    lo[0] = 25.0;
    hi[0] = kInfinity;
  }
  void jacobianStructure(const std::vector<VariableSet>&, std::vector<Nonzero>& nz) const override {
    for (int i = 0; i < 4; ++i) nz.push_back({0, 0, i});
  }
  void evaluate(const Variables& x, Eigen::Ref<Eigen::VectorXd> g) const override { g[0] = x.segment(0).prod(); }
  void jacobian(const Variables& x, double* v) const override {
    const auto s = x.segment(0);
    for (int i = 0; i < 4; ++i) v[i] = s.prod() / s[i];
    v[2] *= 1.0 + error_;
  }

 private:
  double error_;
};

/// g0 = Σ x_i² = 40.
class Sphere : public ConstraintSet {
 public:
  Sphere() : ConstraintSet("sphere") {}
  int rows() const override { return 1; }
  void bounds(Eigen::Ref<Eigen::VectorXd> lo, Eigen::Ref<Eigen::VectorXd> hi) const override { lo[0] = hi[0] = 40.0; }
  void jacobianStructure(const std::vector<VariableSet>&, std::vector<Nonzero>& nz) const override {
    for (int i = 0; i < 4; ++i) nz.push_back({0, 0, i});
  }
  void evaluate(const Variables& x, Eigen::Ref<Eigen::VectorXd> g) const override { g[0] = x.segment(0).squaredNorm(); }
  void jacobian(const Variables& x, double* v) const override {
    for (int i = 0; i < 4; ++i) v[i] = 2.0 * x.segment(0)[i];
  }
};

/// f = x0 x3 (x0 + x1 + x2) + x2.
class Hs71Cost : public CostTerm {
 public:
  Hs71Cost() : CostTerm("hs71") {}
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
};

Problem hs71(double jacobian_error = 0.0) {
  Problem p;
  VariableSet x("x", 4);
  x.values << 1, 5, 5, 1;
  x.lower.setConstant(1.0);
  x.upper.setConstant(5.0);
  p.addVariables(x);
  p.addConstraints(std::make_unique<Product>(jacobian_error));
  p.addConstraints(std::make_unique<Sphere>());
  p.addCost(std::make_unique<Hs71Cost>());
  return p;
}

TEST(Nlp, SolvesHs71ToItsKnownOptimum) {
  Problem p = hs71();
  const SolveReport r = solve(p);
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_EQ(r.status, "Solve_Succeeded");
  const Eigen::Vector4d expected(1.0, 4.7429994, 3.8211503, 1.3794082);
  EXPECT_LT((p.variableSets()[0].values - expected).norm(), 1e-5);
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
    const SolveReport r = solve(p, o);
    EXPECT_TRUE(r.success) << aug << ": " << r.status;
    EXPECT_NEAR(r.final_cost, 17.0140173, 1e-5) << aug;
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
  void jacobianStructure(const std::vector<VariableSet>&, std::vector<Nonzero>& nz) const override { nz.push_back({0, 0, 4}); }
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
