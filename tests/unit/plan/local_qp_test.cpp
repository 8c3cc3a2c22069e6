// The local QP of a problem (nlp/local_qp.hpp) on a closed-form case: the point nearest (2, 1)
// in the unit disc. At the NLP's solution the QP has the same solution; elsewhere its solution
// is the projection onto the linearized constraint's half-plane.
#include <gtest/gtest.h>

#include "squared_distance.hpp"
#include "walkex/plan/nlp/ipopt_solver.hpp"
#include "walkex/plan/nlp/local_qp.hpp"

namespace walkex::plan::nlp {
namespace {

/// x0² + x1² ≤ 1.
class Disc : public ConstraintSet {
 public:
  Disc() : ConstraintSet("disc") {}
  int rows() const override { return 1; }
  void bounds(Eigen::Ref<Eigen::VectorXd> lo, Eigen::Ref<Eigen::VectorXd> hi) const override {
    lo[0] = -kInfinity;
    hi[0] = 1.0;
  }
  void jacobianStructure(const std::vector<VariableSet>&, std::vector<Nonzero>& nz) const override {
    nz = {{0, 0, 0}, {0, 0, 1}};
  }
  void evaluate(const Variables& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g[0] = x.segment(0).squaredNorm();
  }
  void jacobian(const Variables& x, double* v) const override {
    v[0] = 2.0 * x.segment(0)[0];
    v[1] = 2.0 * x.segment(0)[1];
  }
};

Problem nearestInDisc() {
  Problem p;
  VariableSet x("x", 2);
  x.values << 0.1, -0.3;
  p.addVariables(x);
  p.addConstraints(std::make_unique<Disc>());
  p.addCost(std::make_unique<test::SquaredDistance>(Eigen::Vector2d(2.0, 1.0)));
  return p;
}

TEST(LocalQp, AtTheSolutionItHasTheSameSolution) {
  Problem p = nearestInDisc();
  const SolveReport nlp = solve(p);
  ASSERT_TRUE(nlp.success) << nlp.status;
  const Eigen::VectorXd at = p.variableSets()[0].values;
  ASSERT_LT((at - Eigen::Vector2d(2.0, 1.0) / std::sqrt(5.0)).norm(), 1e-6);

  Problem qp = localQp(p, at);
  qp.variableSets()[0].values << 0.1, -0.3;  // the NLP's own start
  const SolveReport r = solve(qp, forQuadraticProblem({}));
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_LT((qp.variableSets()[0].values - at).norm(), 1e-6);
  EXPECT_NEAR(r.final_cost, nlp.final_cost, 1e-6);
}

TEST(LocalQp, ElsewhereItSolvesTheLinearizedConstraint) {
  Problem p = nearestInDisc();
  // At (0.6, 0.8): 1 + 1.2 (x0 − 0.6) + 1.6 (x1 − 0.8) ≤ 1, i.e. 0.6 x0 + 0.8 x1 ≤ 1; (2, 1) is
  // 1 beyond it along its unit normal: the QP's solution is (2, 1) − (0.6, 0.8) = (1.4, 0.2).
  Problem qp = localQp(p, Eigen::Vector2d(0.6, 0.8));
  EXPECT_EQ(qp.constraintCount(), 1);
  const SolveReport r = solve(qp, forQuadraticProblem({}));
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_LT((qp.variableSets()[0].values - Eigen::Vector2d(1.4, 0.2)).norm(), 1e-6);
  EXPECT_THROW(localQp(p, Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(LocalQp, ItIsSolvedWithMumpsWhenTheNlpUsesOurSolver) {
  // Our normal-equations solver needs a limited-memory Hessian's diagonal primal block; the QP
  // has its exact Hessian. A maneuver that solves with ours still gets its QP first guess.
  Problem p = nearestInDisc();
  IpoptOptions ours;
  ours.linear_solver = "normal-equations";
  const IpoptOptions o = forQuadraticProblem(ours);
  EXPECT_EQ(o.linear_solver, "mumps");
  Problem qp = localQp(p, Eigen::Vector2d(0.6, 0.8));
  const SolveReport r = solve(qp, o);
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_LT((qp.variableSets()[0].values - Eigen::Vector2d(1.4, 0.2)).norm(), 1e-6);
}

}  // namespace
}  // namespace walkex::plan::nlp
