// The standing start's levelling (levelledConfiguration): the base as far towards level as the
// legs reach within their limits, the wheel centres where they stood, the heading as asked.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/model/configuration.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"

namespace walkex::control {
namespace {

const model::Model& heap() {
  static const model::Model m =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return m;
}

std::array<Eigen::Vector3d, interface::kLegs> wheelCentres(const Eigen::VectorXd& q) {
  const model::Model& m = heap();
  model::Data d(m);
  model::forwardKinematics(m, d, q);
  std::array<Eigen::Vector3d, interface::kLegs> c;
  for (int l = 0; l < interface::kLegs; ++l)
    c[l] = d.p_frame[m.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER")];
  return c;
}

double tiltDeg(const Eigen::VectorXd& q) {
  const Eigen::Vector3d z = model::baseQuaternion(q).toRotationMatrix().col(2);
  return std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180.0 / M_PI;
}

double yawOf(const Eigen::VectorXd& q) {
  const Eigen::Matrix3d R = model::baseQuaternion(q).toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

bool legsWithinLimits(const Eigen::VectorXd& q) {
  for (const model::Joint& j : heap().joints())
    if (j.leg >= 0 && !j.continuous &&
        (q[j.q_index] < j.limits.lower || q[j.q_index] > j.limits.upper))
      return false;
  return true;
}

// The nominal machine rolled by `deg` about x as a whole, as it stands on a side slope.
Eigen::VectorXd onASideSlope(double deg) {
  Eigen::VectorXd q = heap().nominalConfiguration();
  q.segment<4>(3) =
      Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitX())).coeffs();
  return q;
}

// In roll the nominal posture's legs make up for about 1.7° (HEAP's hips); in pitch for more.
TEST(Levelling, OnAGentleSlopeTheBaseIsLevelAndTheWheelsStayPut) {
  const Eigen::VectorXd q0 = onASideSlope(1.0);
  const Eigen::VectorXd q = levelledConfiguration(heap(), q0);
  EXPECT_LT(tiltDeg(q), 0.1);
  EXPECT_TRUE(legsWithinLimits(q));
  const auto before = wheelCentres(q0), after = wheelCentres(q);
  for (int l = 0; l < interface::kLegs; ++l) EXPECT_LT((after[l] - before[l]).norm(), 0.005) << l;
}

TEST(Levelling, OnASlopeTooSteepForTheLegsItLevelsAsFarAsTheyReach) {
  const Eigen::VectorXd q0 = onASideSlope(10.0);
  const Eigen::VectorXd q = levelledConfiguration(heap(), q0);
  EXPECT_LT(tiltDeg(q), 10.0 - 1.0);  // levelled some way
  EXPECT_GT(tiltDeg(q), 0.1);         // not all the way: the legs' limits
  EXPECT_TRUE(legsWithinLimits(q));
  const auto before = wheelCentres(q0), after = wheelCentres(q);
  for (int l = 0; l < interface::kLegs; ++l) EXPECT_LT((after[l] - before[l]).norm(), 0.005) << l;
}

TEST(Levelling, TheBaseTakesTheHeadingAskedFor) {
  const Eigen::VectorXd q0 = onASideSlope(4.0);
  const double yaw = 3.0 * M_PI / 180.0;
  const Eigen::VectorXd q = levelledConfiguration(heap(), q0, yaw);
  EXPECT_NEAR(yawOf(q), yaw, 1e-6);
  EXPECT_LT(tiltDeg(q), 4.0);  // no more tilted than it stood
  EXPECT_TRUE(legsWithinLimits(q));
}

}  // namespace
}  // namespace walkex::control
