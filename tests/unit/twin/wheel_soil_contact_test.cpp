// The wheel–soil force element on flat and sloped ground, firm and muddy.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "walkex/twin/wheel_soil_contact.hpp"

namespace walkex::twin {
namespace {

terrain::HeightField plane(double grade_x) {
  terrain::HeightField h(-5, -5, 0.1, 101, 101);
  for (int j = 0; j < h.ny(); ++j)
    for (int i = 0; i < h.nx(); ++i) h.at(i, j) = grade_x * (h.x0() + 0.1 * i);
  return h;
}

terrain::SoilParameters mud() {
  terrain::SoilParameters s;
  s.n = 0.5;
  s.k_c = 13190;
  s.k_phi = 692150;
  s.cohesion = 4140;
  s.friction_angle = 13 * std::numbers::pi / 180;
  s.shear_modulus = 0.025;
  return s;
}

const WheelGeometry kWheel;
const double kLoad = 14631 * 9.81 / 4;

/// Wheel centre height above the ground point below it at which the static normal force equals
/// `load`, found by bisection on the force element itself.
double equilibriumSinkage(const terrain::HeightField& g, const terrain::SoilParameters& soil, double load) {
  double lo = 0.0, hi = 0.5;  // sinkage bracket
  WheelState s;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    const Eigen::Vector3d n = g.normal(0, 0);
    s.center = Eigen::Vector3d(0, 0, g.height(0, 0)) + (kWheel.radius - mid) * n;
    const WheelContact c = wheelSoilContact(kWheel, s, g, soil);
    (c.normal_force < load ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(WheelSoilContact, NoContactAboveTheGround) {
  WheelState s;
  s.center = {0, 0, kWheel.radius + 0.01};
  const WheelContact c = wheelSoilContact(kWheel, s, plane(0.0), terrain::SoilParameters{});
  EXPECT_FALSE(c.in_contact);
  EXPECT_EQ(c.force.norm(), 0.0);
}

TEST(WheelSoilContact, StaticSinkageIsBekkersOnFlatAndSlopedGround) {
  for (const auto& soil : {terrain::SoilParameters{}, mud()}) {
    const double z0 = bekkerStaticSinkage(kWheel, soil, kLoad);
    for (double grade : {0.0, 0.18}) {  // flat and ≈ 10°
      const double z = equilibriumSinkage(plane(grade), soil, kLoad);
      EXPECT_NEAR(z, z0, 1e-3 * z0) << "grade " << grade;
    }
  }
  // Firm ground sinks about 2 cm under a quarter of the machine, the mud about 9 cm.
  EXPECT_NEAR(bekkerStaticSinkage(kWheel, terrain::SoilParameters{}, kLoad), 0.0185, 0.001);
  EXPECT_NEAR(bekkerStaticSinkage(kWheel, mud(), kLoad), 0.0896, 0.001);
}

TEST(WheelSoilContact, ForceFollowsTheTerrainNormalAndRollingDirection) {
  const terrain::HeightField g = plane(0.18);
  WheelState s;
  const Eigen::Vector3d n = g.normal(0, 0);
  s.center = Eigen::Vector3d(0, 0, 0) + (kWheel.radius - 0.02) * n;
  const WheelContact c = wheelSoilContact(kWheel, s, g, terrain::SoilParameters{});
  ASSERT_TRUE(c.in_contact);
  EXPECT_LE((c.normal - Eigen::Vector3d(-0.18, 0, 1).normalized()).norm(), 1e-9);
  EXPECT_NEAR(c.rolling.dot(c.normal), 0.0, 1e-12);
  EXPECT_GT(c.rolling.x(), 0.9);   // axis +y on ground normal ≈ z: forward is +x
  EXPECT_GT(c.rolling.z(), 0.1);   // … up the slope
  EXPECT_NEAR(c.force.dot(c.normal), c.normal_force, 1e-6 * c.normal_force);  // at rest: normal only
  EXPECT_NEAR((c.force - c.normal_force * c.normal).norm(), 0.0, 1e-6 * c.normal_force);
}

TEST(WheelSoilContact, RollingResistanceGrowsWithSinkage) {
  const terrain::HeightField g = plane(0.0);
  double previous = 0.0;
  for (double z : {0.01, 0.03, 0.06, 0.1}) {
    WheelState s;
    s.center = {0, 0, kWheel.radius - z};
    s.velocity = {0.5, 0, 0};
    s.spin = 0.5 / kWheel.radius;  // free rolling: no slip
    const WheelContact c = wheelSoilContact(kWheel, s, g, mud());
    EXPECT_GT(c.rolling_resistance, previous) << z;
    EXPECT_LT(c.force.dot(c.rolling), 0.0) << z;  // it brakes a free-rolling wheel
    previous = c.rolling_resistance;
  }
}

TEST(WheelSoilContact, TractionRisesWithSlipAndSaturates) {
  const terrain::HeightField g = plane(0.0);
  const terrain::SoilParameters soil = mud();
  const double z = bekkerStaticSinkage(kWheel, soil, kLoad);
  double previous = 0.0, max_shear = 0.0;
  for (double slip : {0.02, 0.05, 0.1, 0.2, 0.4, 0.8, 1.0}) {
    WheelState s;
    s.center = {0, 0, kWheel.radius - z};
    s.velocity = {(1.0 - slip) * 1.0, 0, 0};
    s.spin = 1.0 / kWheel.radius;  // rim speed 1 m/s, driving
    const WheelContact c = wheelSoilContact(kWheel, s, g, soil);
    EXPECT_NEAR(c.slip, slip, 1e-12);
    EXPECT_GT(c.traction, previous) << slip;
    const double L = kWheel.radius * std::acos(1.0 - z / kWheel.radius);
    max_shear = kWheel.width * L * soil.cohesion + c.normal_force * std::tan(soil.friction_angle);
    EXPECT_LT(c.traction, max_shear);
    previous = c.traction;
  }
  EXPECT_GT(previous, 0.8 * max_shear);  // near saturation at full slip
  // Braking (the rim slower than the ground) reverses it.
  WheelState s;
  s.center = {0, 0, kWheel.radius - z};
  s.velocity = {1.0, 0, 0};
  s.spin = 0.5 / kWheel.radius;
  EXPECT_LT(wheelSoilContact(kWheel, s, g, soil).traction, 0.0);
}

TEST(WheelSoilContact, LateralSlideIsResistedAndDampingNeverPulls) {
  const terrain::HeightField g = plane(0.0);
  WheelState s;
  s.center = {0, 0, kWheel.radius - 0.02};
  s.velocity = {0, 0.3, 0};
  const WheelContact slide = wheelSoilContact(kWheel, s, g, terrain::SoilParameters{});
  EXPECT_LT(slide.force.y(), 0.0);
  s.velocity = {0, 0, 5.0};  // leaving the ground fast
  const WheelContact leaving = wheelSoilContact(kWheel, s, g, terrain::SoilParameters{});
  EXPECT_GE(leaving.normal_force, 0.0);
  s.velocity = {0, 0, -0.2};  // pressing in
  const WheelContact pressing = wheelSoilContact(kWheel, s, g, terrain::SoilParameters{});
  s.velocity = Eigen::Vector3d::Zero();
  EXPECT_GT(pressing.normal_force, wheelSoilContact(kWheel, s, g, terrain::SoilParameters{}).normal_force);
}

}  // namespace
}  // namespace walkex::twin
