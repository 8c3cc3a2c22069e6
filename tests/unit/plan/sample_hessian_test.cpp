// SampleConstraint's second derivatives on a constraint made for the check: rows that share some
// coordinates and not others (so that coordinates no row shares are differenced together), one
// of them with curvature in the rates. Checked against central differences of its gradient; and
// the multiplier floor leaves out exactly the samples at or below it; and the rows at the ends
// left out (omitStart, omitEnd) are those of the first and last node, the rest as they were.
#include <memory>

#include <gtest/gtest.h>

#include "dense_hessian.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/collocation.hpp"
#include "walkex/plan/nlp/hessian_check.hpp"

namespace walkex::plan {
namespace {

/// Four coordinates: g0 = x0² x1 + x0 ẋ1 ẋ1 (in {0, 1}), g1 = sin(x0) x2 + x2 ẋ2 (in {0, 2}),
/// g2 = x3³ (in {3}). Columns 1, 2 and 3 share no row with each other.
class Toy : public SampleConstraint {
 public:
  Toy(const Grid& grid, PlanKinematics& kin) : SampleConstraint("toy", grid, kin) {}

 protected:
  int rowsPerSample() const override { return 3; }
  void rowColumns(int row, std::vector<int>& columns) const override {
    static const std::vector<int> kColumns[3] = {{0, 1}, {0, 2}, {3}};
    columns = kColumns[row];
  }
  void rowBounds(const Sample&, Eigen::Ref<Eigen::VectorXd> lo,
                 Eigen::Ref<Eigen::VectorXd> hi) const override {
    lo.setConstant(-1.0);
    hi.setConstant(1.0);
  }
  void evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                      Eigen::Ref<Eigen::VectorXd> g, Eigen::MatrixXd* Gx,
                      Eigen::MatrixXd* Gv) const override {
    g << x[0] * x[0] * x[1] + x[0] * v[1] * v[1], std::sin(x[0]) * x[2] + x[2] * v[2],
        x[3] * x[3] * x[3];
    if (Gx == nullptr) return;
    (*Gx)(0, 0) = 2 * x[0] * x[1] + v[1] * v[1];
    (*Gx)(0, 1) = x[0] * x[0];
    (*Gv)(0, 1) = 2 * x[0] * v[1];
    (*Gx)(1, 0) = std::cos(x[0]) * x[2];
    (*Gx)(1, 2) = std::sin(x[0]) + v[2];
    (*Gv)(1, 2) = x[2];
    (*Gx)(2, 3) = 3 * x[3] * x[3];
  }
};

struct Rig {
  model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  PlanKinematics kin{m};  // the base class keeps one; the toy does not use it
  Grid grid{3, 3.0, 4, 3};
  nlp::Problem problem;
  const Toy* toy = nullptr;
  Rig() {
    const int n = grid.nodes() * 4;
    nlp::VariableSet x("x", n), xd("xd", n);
    x.values = Eigen::VectorXd::LinSpaced(n, -0.8, 1.1);
    xd.values = Eigen::VectorXd::LinSpaced(n, 0.6, -0.9);
    problem.addVariables(x);
    problem.addVariables(xd);
    auto c = std::make_unique<Toy>(grid, kin);
    toy = c.get();
    problem.addConstraints(std::move(c));
  }
  Eigen::VectorXd start() const {
    Eigen::VectorXd x(problem.variableCount());
    problem.start(x);
    return x;
  }
  /// The Lagrangian's Hessian at the start for these multipliers, dense.
  Eigen::MatrixXd hessian(const Eigen::VectorXd& lambda) {
    problem.setHessianWithConstraints(true);
    return test::denseHessian(problem, start(), 0.0, lambda);
  }
};

TEST(SampleHessian, CoordinatesDifferencedTogetherGiveTheHessianOfTheirGradient) {
  Rig r;
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(r.problem.constraintCount(), -1.5, 2.0);
  const nlp::HessianCheck c = nlp::checkLagrangianHessian(r.problem, r.start(), lambda);
  EXPECT_EQ(c.beyond, 0) << c.describe();
  EXPECT_LT(c.worst, 1e-6) << c.describe();
}

TEST(SampleHessian, SamplesWhoseMultipliersAreAtOrBelowTheFloorAddNoCurvature) {
  Rig r;
  const int m = r.problem.constraintCount();
  Eigen::VectorXd lambda = Eigen::VectorXd::Constant(m, 0.8);
  const Eigen::MatrixXd full = r.hessian(lambda);
  ASSERT_GT(full.cwiseAbs().maxCoeff(), 0.1);
  // The first sample's three multipliers small: at a floor above them that sample adds nothing,
  // the rest is as before; with the floor just below them, all of it is there.
  lambda.head<3>().setConstant(1e-4);
  const Eigen::MatrixXd scaled = r.hessian(lambda);
  r.problem.setHessianMultiplierFloor(1e-3);
  const Eigen::MatrixXd floored = r.hessian(lambda);
  Eigen::VectorXd first_only = Eigen::VectorXd::Zero(m);
  first_only.head<3>().setConstant(1e-4);
  r.problem.setHessianMultiplierFloor(0.0);
  const Eigen::MatrixXd first = r.hessian(first_only);
  ASSERT_GT(first.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((floored - (scaled - first)).cwiseAbs().maxCoeff(), 1e-12);
  r.problem.setHessianMultiplierFloor(0.9e-4);
  EXPECT_LT((r.hessian(lambda) - scaled).cwiseAbs().maxCoeff(), 1e-12);
  // A set's own floor, by name, over the shared one; another set's name changes nothing.
  r.problem.setHessianMultiplierFloor(0.0, {{"toy", 1e-3}});
  EXPECT_LT((r.hessian(lambda) - floored).cwiseAbs().maxCoeff(), 1e-12);
  r.problem.setHessianMultiplierFloor(1e-3, {{"toy", 0.9e-4}});
  EXPECT_LT((r.hessian(lambda) - scaled).cwiseAbs().maxCoeff(), 1e-12);
  r.problem.setHessianMultiplierFloor(0.0, {{"not_toy", 1e-3}});
  EXPECT_LT((r.hessian(lambda) - scaled).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SampleHessian, TheStartsAndTheEndsRowsAreLeftOutAndTheRestKept) {
  Rig full, cut;
  auto toy = std::make_unique<Toy>(cut.grid, cut.kin);
  toy->omitStart();
  toy->omitEnd();
  nlp::Problem trimmed;
  for (const nlp::VariableSet& set : cut.problem.variableSets()) trimmed.addVariables(set);
  trimmed.addConstraints(std::move(toy));
  const int per_sample = 3, samples = static_cast<int>(full.grid.samples().size());
  ASSERT_EQ(full.problem.constraintCount(), per_sample * samples);
  ASSERT_EQ(trimmed.constraintCount(), per_sample * (samples - 2));
  const Eigen::VectorXd x = full.start();
  Eigen::VectorXd all(full.problem.constraintCount()), some(trimmed.constraintCount());
  full.problem.constraintValues(x.data(), all);
  trimmed.constraintValues(x.data(), some);
  EXPECT_EQ(some, all.segment(per_sample, some.size()));
}

}  // namespace
}  // namespace walkex::plan
