// The body's clearance above the map (BodyClearance): a smooth minimum at most the lowest corner's
// gap and within log(n)/k of it, rising with the base one for one over flat ground, its gradient
// against central differences on a rough map, and a body over no map refused.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "walkex/model/load.hpp"
#include "walkex/plan/constraints.hpp"

namespace walkex::plan {
namespace {

struct Rig {
  model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  PlanKinematics kin{m};
  Grid grid{2, 2.0, kin.nx()};
  std::vector<BodyPoint> points =
      CollisionCovers::of(m, CollisionPairs::heap(m, model::defaultUrdfPath()), 0.3).ground_points;
  Eigen::VectorXd x0 = standing();

  Eigen::VectorXd standing() {
    Eigen::VectorXd x = kin.planCoordinates(m.nominalConfiguration());
    x[2] = 0.86;  // the base's standing height over flat ground
    return x;
  }

  double clearance(const terrain::HeightField& map, const Eigen::VectorXd& x, double softness,
                   Eigen::RowVectorXd* gradient = nullptr) {
    BodyClearance c(grid, kin, map, points, 0.15, softness);
    kin.setState(x);
    return c.smoothClearance(gradient);
  }
  // The lowest corner's gap over the map, from the forward kinematics.
  double lowest(const terrain::HeightField& map, const Eigen::VectorXd& x) {
    kin.setState(x);
    double low = INFINITY;
    for (const BodyPoint& p : points) {
      const Eigen::Vector3d c = kin.data().p_world[p.body] + kin.data().R_world[p.body] * p.local;
      if (const auto h = map.tryHeight(c.x(), c.y())) low = std::min(low, c.z() - *h);
    }
    return low;
  }
};

TEST(BodyClearance, TheCornersOfTheBodyCabinAndArmOnly) {
  Rig r;
  ASSERT_EQ(r.points.size(), 8u * 5u);  // BASE, CABIN, DIPPER_LINK, TELE_LINK, SHOVEL
  for (const BodyPoint& p : r.points) {
    const model::Body& b = r.m.body(p.body);
    EXPECT_TRUE(b.joint < 0 || r.m.joint(b.joint).leg < 0) << b.name;
  }
}

TEST(BodyClearance, ASmoothMinimumJustBelowTheLowestSphereRisingWithTheBase) {
  Rig r;
  const terrain::HeightField flat(-10.0, -10.0, 0.5, 41, 41);
  const double softness = 0.005;
  const double d = r.clearance(flat, r.x0, softness), low = r.lowest(flat, r.x0);
  EXPECT_LE(d, low);
  EXPECT_GE(d, low - std::log(static_cast<double>(r.points.size())) * softness);
  EXPECT_GT(low, 0.2);  // the standing machine's body well above flat ground
  EXPECT_LT(low, 0.86);
  Eigen::VectorXd up = r.x0;
  up[2] += 0.1;
  EXPECT_NEAR(r.clearance(flat, up, softness), d + 0.1, 1e-9);
}

TEST(BodyClearance, ItsGradientMatchesCentralDifferencesOnARoughMap) {
  Rig r;
  terrain::HeightField map(-10.0, -10.0, 0.5, 41, 41);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int j = 0; j < map.ny(); ++j)
    for (int i = 0; i < map.nx(); ++i) map.at(i, j) = 0.05 * n(rng);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd x = r.x0;
    for (int i = 0; i < x.size(); ++i) x[i] += (i < 3 ? 0.3 : 0.1) * n(rng);
    Eigen::RowVectorXd g(r.kin.nx());
    r.clearance(map, x, 0.05, &g);
    ASSERT_GT(g.cwiseAbs().maxCoeff(), 0.1);
    for (int i = 0; i < x.size(); ++i) {
      const double h = 1e-6;
      Eigen::VectorXd a = x, b = x;
      a[i] += h;
      b[i] -= h;
      const double fd = (r.clearance(map, a, 0.05) - r.clearance(map, b, 0.05)) / (2.0 * h);
      EXPECT_NEAR(g[i], fd, 1e-5 * (1.0 + std::abs(fd))) << "coordinate " << i;
    }
  }
}

TEST(BodyClearance, ABodyOverNoMapIsRefused) {
  Rig r;
  const terrain::HeightField far(100.0, 100.0, 0.5, 5, 5);
  EXPECT_THROW(r.clearance(far, r.x0, 0.005), std::out_of_range);
}

}  // namespace
}  // namespace walkex::plan
