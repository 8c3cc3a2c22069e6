// Lateral-slip compensation: one crab angle towards the planned track, proportional plus integral,
// faded out towards standstill, clamped, and only in a drive.
#include <gtest/gtest.h>

#include <cmath>

#include "walkex/control/steering_compensation.hpp"

namespace walkex::control {
namespace {

constexpr double kDt = 0.01;

// A drive along +x at `speed`, the base planned at the origin: q = position, quaternion (x y z w).
interface::ReferencePoint driveAlongX(double speed, bool drive = true) {
  interface::ReferencePoint p;
  p.q = Eigen::VectorXd::Zero(7);
  p.q[6] = 1.0;
  p.u = Eigen::VectorXd::Zero(6);
  p.u[0] = speed;
  for (auto& w : p.wheel_velocity) w = Eigen::Vector3d(speed, 0, 0);
  p.drive = drive;
  return p;
}

SteeringGains gains() {
  SteeringGains g;
  g.gain = 2.0;
  g.integral = 1.0;
  g.max_angle = 0.17;
  g.full_speed = 0.2;
  return g;
}

TEST(SteeringCompensation, SteersTowardsThePlannedTrackInProportionToTheError) {
  SteeringCompensation s(gains());
  // The base 5 cm right of the track (−y while driving +x): steer left, k_e·e on the first tick.
  const double d = s.update(Eigen::Vector3d(0, -0.05, 0), driveAlongX(0.5), kDt);
  EXPECT_NEAR(d, 2.0 * 0.05 + 1.0 * 0.05 * kDt, 1e-12);
  SteeringCompensation left(gains());
  EXPECT_NEAR(left.update(Eigen::Vector3d(0, 0.05, 0), driveAlongX(0.5), kDt), -d, 1e-12);
  // Reversing, "left of travel" turns with the direction of travel.
  SteeringCompensation reverse(gains());
  EXPECT_NEAR(reverse.update(Eigen::Vector3d(0, -0.05, 0), driveAlongX(-0.5), kDt), -d, 1e-12);
}

TEST(SteeringCompensation, TheIntegralFindsASteadySlipAngle) {
  SteeringCompensation s(gains());
  for (int k = 0; k < 100; ++k) s.update(Eigen::Vector3d(0, -0.02, 0), driveAlongX(0.5), kDt);
  EXPECT_NEAR(s.integral(), 100 * 1.0 * 0.02 * kDt, 1e-12);
  EXPECT_NEAR(s.angle(), 2.0 * 0.02 + s.integral(), 1e-12);
}

TEST(SteeringCompensation, ClampedAndFadedTowardsStandstill) {
  SteeringCompensation s(gains());
  EXPECT_DOUBLE_EQ(s.update(Eigen::Vector3d(0, -1.0, 0), driveAlongX(0.5), kDt), 0.17);
  SteeringCompensation slow(gains());
  // At a quarter of full_speed, a quarter of the correction.
  EXPECT_NEAR(slow.update(Eigen::Vector3d(0, -0.05, 0), driveAlongX(0.05), kDt),
              0.25 * (2.0 * 0.05 + 0.25 * 1.0 * 0.05 * kDt), 1e-12);
  SteeringCompensation standing(gains());
  EXPECT_DOUBLE_EQ(standing.update(Eigen::Vector3d(0, -0.05, 0), driveAlongX(0.0), kDt), 0.0);
  // Judged at the plan's own speed: a plan paced to a tenth is still a 0.5 m/s drive.
  SteeringCompensation paced(gains());
  interface::ReferencePoint p = driveAlongX(0.05);
  p.pace = 0.1;
  EXPECT_NEAR(paced.update(Eigen::Vector3d(0, -0.05, 0), p, kDt), 2.0 * 0.05 + 1.0 * 0.05 * kDt,
              1e-12);
}

TEST(SteeringCompensation, OnlyInADriveAndOffWithoutGains) {
  SteeringCompensation s(gains());
  EXPECT_DOUBLE_EQ(s.update(Eigen::Vector3d(0, -0.05, 0), driveAlongX(0.5, false), kDt), 0.0);
  SteeringCompensation off{SteeringGains{}};
  EXPECT_FALSE(off.enabled());
  EXPECT_DOUBLE_EQ(off.update(Eigen::Vector3d(0, -0.05, 0), driveAlongX(0.5), kDt), 0.0);
  EXPECT_THROW(SteeringCompensation(SteeringGains{-1.0, 0.0, 0.1, 0.2}), std::exception);
  EXPECT_THROW(SteeringCompensation(SteeringGains{1.0, 0.0, 0.1, NAN}), std::exception);
}

}  // namespace
}  // namespace walkex::control
