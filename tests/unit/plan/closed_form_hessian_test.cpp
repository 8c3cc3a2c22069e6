// The closed-form second derivatives of the wheel-contact, rolling, shovel-speed and body-clearance
// rows against two oracles at a state off the nominal one, on a map that is neither flat nor
// planar: the same sets' Hessian by forward differences of their first derivatives
// (SampleConstraint's other path), and central differences of the problem's gradient ∇f + Jᵀλ
// (nlp::checkLagrangianHessian).
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "dense_hessian.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/constraints.hpp"
#include "walkex/plan/nlp/hessian_check.hpp"

namespace walkex::plan {
namespace {

struct Rig {
  model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  PlanKinematics kin{m};
  LegFrames legs{m};
  terrain::HeightField map{-10.0, -10.0, 0.5, 41, 41};
  Grid grid{2, 2.0, kin.nx()};
  nlp::Problem problem;
  std::vector<SampleConstraint*> sets;
  Eigen::VectorXd lambda;

  Rig() {
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int j = 0; j < map.ny(); ++j)
      for (int i = 0; i < map.nx(); ++i) map.at(i, j) = 0.05 * n(rng);
    const int nodes = grid.nodes(), nx = kin.nx();
    nlp::VariableSet x("x", nodes * nx), xd("xd", nodes * nx);
    const Eigen::VectorXd x0 = kin.planCoordinates(m.nominalConfiguration());
    for (int k = 0; k < nodes; ++k) {
      for (int i = 0; i < nx; ++i) {
        x.values[k * nx + i] = x0[i] + (i < 3 ? 0.3 : 0.1) * n(rng);
        xd.values[k * nx + i] = 0.5 * n(rng);
      }
    }
    problem.addVariables(x);
    problem.addVariables(xd);
    add(std::make_unique<WheelContact>(grid, kin, legs, map, 0.63, std::array<double, 4>{}));
    add(std::make_unique<WheelRolling>(grid, kin, legs, 0.63));
    add(std::make_unique<ShovelSpeed>(grid, kin, 0.5));
    // Softness 0.05: several corners weigh in at this state.
    add(std::make_unique<BodyClearance>(
        grid, kin, map,
        CollisionCovers::of(m, CollisionPairs::heap(m, model::defaultUrdfPath()), 0.3)
            .ground_points,
        0.15, 0.05));
    lambda.resize(problem.constraintCount());
    for (int i = 0; i < lambda.size(); ++i) lambda[i] = n(rng);
  }
  void add(std::unique_ptr<SampleConstraint> c) {
    sets.push_back(c.get());
    problem.addConstraints(std::move(c));
  }
  Eigen::VectorXd start() const {
    Eigen::VectorXd x(problem.variableCount());
    problem.start(x);
    return x;
  }
  Eigen::MatrixXd hessian(bool by_differences) {
    for (SampleConstraint* s : sets) s->setHessianByDifferences(by_differences);
    problem.setHessianWithConstraints(true);
    return test::denseHessian(problem, start(), 0.0, lambda);
  }
};

TEST(ClosedFormHessian, TheContactRollingAndShovelRowsMatchTheirDifferences) {
  Rig r;
  const Eigen::MatrixXd closed = r.hessian(false), differenced = r.hessian(true);
  ASSERT_GT(closed.cwiseAbs().maxCoeff(), 1.0);
  const Eigen::MatrixXd error = (closed - differenced)
                                    .cwiseAbs()
                                    .cwiseQuotient((1.0 + differenced.cwiseAbs().array()).matrix());
  EXPECT_LT(error.maxCoeff(), 1e-5);
}

TEST(ClosedFormHessian, TheContactRollingAndShovelRowsMatchDifferencesOfTheGradient) {
  Rig r;
  for (SampleConstraint* s : r.sets) s->setHessianByDifferences(false);
  const nlp::HessianCheck c = nlp::checkLagrangianHessian(r.problem, r.start(), r.lambda);
  EXPECT_EQ(c.beyond, 0) << c.describe();
  EXPECT_LT(c.worst, 1e-5) << c.describe();
}

}  // namespace
}  // namespace walkex::plan
