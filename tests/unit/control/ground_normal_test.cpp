// The ground's normal from the stance wheels' centres: exact on a plane, three wheels enough,
// none believed from wheels on a line or a plane too steep, low-passed, off when disabled.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include <Eigen/Geometry>

#include "walkex/control/ground_normal.hpp"

namespace walkex::control {
namespace {

using Centres = std::array<Eigen::Vector3d, interface::kLegs>;
constexpr std::array<bool, interface::kLegs> kAll{true, true, true, true};

// HEAP-like wheel centres (LF, RF, LH, RH) on a plane through (0, 0, 0.6) with normal n.
Centres onPlane(const Eigen::Vector3d& n) {
  const std::array<Eigen::Vector2d, interface::kLegs> xy{
      Eigen::Vector2d(2.0, 1.5), Eigen::Vector2d(2.0, -1.5), Eigen::Vector2d(-1.8, 1.3),
      Eigen::Vector2d(-1.8, -1.3)};
  Centres c;
  for (int l = 0; l < interface::kLegs; ++l)
    c[l] = Eigen::Vector3d(xy[l].x(), xy[l].y(),
                           0.6 - (n.x() * xy[l].x() + n.y() * xy[l].y()) / n.z());
  return c;
}

Eigen::Vector3d tilted(double deg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(deg * M_PI / 180.0, axis.normalized()) * Eigen::Vector3d::UnitZ();
}

TEST(GroundNormal, APlanesNormalFromFourOrThreeWheels) {
  const Eigen::Vector3d n = tilted(12.0, Eigen::Vector3d(1, 2, 0));
  const auto four = GroundNormal::fit(onPlane(n), kAll);
  ASSERT_TRUE(four);
  EXPECT_LT((*four - n).norm(), 1e-12);
  const auto three = GroundNormal::fit(onPlane(n), {true, false, true, true});
  ASSERT_TRUE(three);
  EXPECT_LT((*three - n).norm(), 1e-12);
}

TEST(GroundNormal, TheLeastSquaresPlaneOfWheelsOffIt) {
  // One wheel 0.1 m up (a bump): the plane through the four tilts towards it, and stays upward.
  Centres c = onPlane(Eigen::Vector3d::UnitZ());
  c[0].z() += 0.1;
  const auto f = GroundNormal::fit(c, kAll);
  ASSERT_TRUE(f);
  EXPECT_GT(f->z(), 0.99);
  EXPECT_LT(f->x(), 0.0);  // rising towards +x, +y: the normal leans to −x, −y
  EXPECT_LT(f->y(), 0.0);
}

TEST(GroundNormal, NothingFromTwoWheelsWheelsOnALineOrNonFiniteCentres) {
  const Centres c = onPlane(Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(GroundNormal::fit(c, {true, false, false, true}));
  Centres line = c;
  line[1] = 0.5 * (line[0] + line[3]);  // RF on the line LF–RH
  EXPECT_FALSE(GroundNormal::fit(line, {true, true, false, true}));
  Centres bad = c;
  bad[2].z() = NAN;
  EXPECT_FALSE(GroundNormal::fit(bad, kAll));
}

TEST(GroundNormal, LowPassedAndKeptWhenNotBelieved) {
  GroundNormalOptions o;
  o.enabled = true;
  o.filter_s = 0.2;
  o.max_tilt = 30.0 * M_PI / 180.0;
  GroundNormal g(o);
  const Eigen::Vector3d flat = Eigen::Vector3d::UnitZ(),
                        slope = tilted(10.0, Eigen::Vector3d::UnitX());
  EXPECT_LT((g.update(onPlane(flat), kAll, 0.0) - flat).norm(), 1e-12);  // the first: as fitted
  g.update(onPlane(slope), kAll, 0.01);
  const double first = std::acos(g.normal().dot(flat));
  EXPECT_GT(first, 0.0);
  EXPECT_LT(first, 0.1 * 10.0 * M_PI / 180.0);  // a tick of 0.01 s against 0.2 s: about 1/21
  for (int k = 0; k < 300; ++k) g.update(onPlane(slope), kAll, 0.01);
  EXPECT_LT((g.normal() - slope).norm(), 1e-4);                           // 3 s: converged
  g.update(onPlane(tilted(40.0, Eigen::Vector3d::UnitY())), kAll, 0.01);  // too steep
  EXPECT_LT((g.normal() - slope).norm(), 1e-4);
  g.update(onPlane(flat), {true, true, false, false}, 0.01);  // two wheels
  EXPECT_LT((g.normal() - slope).norm(), 1e-4);
  GroundNormal off{GroundNormalOptions{}};
  EXPECT_EQ(off.update(onPlane(slope), kAll, 0.01), Eigen::Vector3d::UnitZ());
  EXPECT_THROW(GroundNormal(GroundNormalOptions{true, -1.0, 0.5}), std::exception);
}

}  // namespace
}  // namespace walkex::control
