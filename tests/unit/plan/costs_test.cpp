// Each cost term's gradient against central differences of its value, and its declared Hessian
// against central differences of its gradient (all but the height over the map are quadratic),
// on a small grid at random variables.
#include <random>

#include <gtest/gtest.h>

#include "walkex/plan/costs.hpp"

namespace walkex::plan {
namespace {

TEST(PlanCosts, GradientsAndHessiansMatchFiniteDifferences) {
  const int nx = 8, intervals = 3;
  const Grid grid(intervals, 3.0, nx, 3);
  nlp::Problem p;
  p.addVariables(nlp::VariableSet("x", grid.nodes() * nx));
  p.addVariables(nlp::VariableSet("xd", grid.nodes() * nx));
  Eigen::VectorXd nominal = Eigen::VectorXd::LinSpaced(nx, -0.5, 0.5),
                  weights = Eigen::VectorXd::LinSpaced(nx, 0.1, 2.0);
  p.addCost(std::make_unique<TerminalPosture>(grid, nominal, std::vector<int>{6, 7}, 3.0));
  p.addCost(std::make_unique<WheelSpeedDifference>(grid, std::vector<std::array<int, 2>>{{6, 7}},
                                                   0.6, 2.0));
  p.addCost(std::make_unique<Smoothness>(grid, weights));
  p.addCost(std::make_unique<RateEffort>("arm_effort", grid, std::vector<int>{5}, 1.5));
  p.addCost(std::make_unique<BaseHold>(
      "base_attitude", grid, std::vector<std::pair<int, double>>{{3, 0.0}, {4, 0.0}}, 4.0));
  p.addCost(std::make_unique<BaseHold>("base_height", grid,
                                       std::vector<std::pair<int, double>>{{2, 0.7}}, 2.5));
  // Over a rough map (not quadratic there: its Hessian carries the map's twist).
  terrain::HeightField map(-10.0, -10.0, 0.5, 41, 41);
  std::mt19937 terrain_rng(7);
  std::normal_distribution<double> bumps(0.0, 0.1);
  for (int j = 0; j < map.ny(); ++j)
    for (int i = 0; i < map.nx(); ++i) map.at(i, j) = bumps(terrain_rng);
  p.addCost(std::make_unique<BaseHeightOverMap>(grid, map, 0.8, 1.5));
  ASSERT_TRUE(p.costHessianAvailable());
  const int n = p.variableCount();
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = normal(rng);

  Eigen::VectorXd g(n), gp(n), gm(n);
  p.costGradient(x.data(), g);
  const double h = 1e-6;
  Eigen::MatrixXd H_fd(n, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    EXPECT_NEAR(g[i], (p.cost(xp.data()) - p.cost(xm.data())) / (2 * h),
                1e-5 * (1 + std::abs(g[i])))
        << i;
    p.costGradient(xp.data(), gp);
    p.costGradient(xm.data(), gm);
    H_fd.col(i) = (gp - gm) / (2 * h);
  }
  const int nnz = p.hessianNonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz);
  p.hessianStructure(rows.data(), cols.data());
  p.hessianValues(x.data(), 1.0, nullptr, values.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < nnz; ++k) {
    ASSERT_GE(rows[k], cols[k]);
    H(rows[k], cols[k]) += values[k];
    if (rows[k] != cols[k]) H(cols[k], rows[k]) += values[k];
  }
  EXPECT_LT((H - H_fd).cwiseAbs().maxCoeff(), 1e-4 * (1 + H_fd.cwiseAbs().maxCoeff()));
  EXPECT_GT(H.cwiseAbs().maxCoeff(), 1.0);  // it is there
}

}  // namespace
}  // namespace walkex::plan
