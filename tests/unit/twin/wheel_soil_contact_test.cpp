// The wheel–soil force element on flat and sloped ground, firm and muddy.
#include <cmath>

#include <Eigen/Geometry>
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

const WheelGeometry kWheel{0.6296, 0.6};  // HEAP's wheel
const double kLoad = 14631 * 9.81 / 4;
constexpr double kDt = 1e-3;

/// The contact of a fresh patch (no shear yet): the static normal force and kinematics.
WheelContact freshContact(const WheelState& s, const terrain::HeightField& g,
                          const terrain::SoilParameters& soil) {
  WheelSoilContact c;
  return c.update(kWheel, s, g, soil, ContactOptions{}, kDt);
}

/// The contact after holding a state long enough for the patch's shear to settle.
WheelContact settled(const WheelState& s, const terrain::HeightField& g,
                     const terrain::SoilParameters& soil, int steps = 5000) {
  WheelSoilContact c;
  WheelContact out;
  for (int k = 0; k < steps; ++k) out = c.update(kWheel, s, g, soil, ContactOptions{}, kDt);
  return out;
}

/// Wheel centre height above the ground point below it at which the static normal force equals
/// `load`, found by bisection on the force element itself.
double equilibriumSinkage(const terrain::HeightField& g, const terrain::SoilParameters& soil,
                          double load) {
  double lo = 0.0, hi = 0.5;  // sinkage bracket
  WheelState s;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    const Eigen::Vector3d n = g.normal(0, 0);
    s.center = Eigen::Vector3d(0, 0, g.height(0, 0)) + (kWheel.radius - mid) * n;
    const WheelContact c = freshContact(s, g, soil);
    (c.normal_force < load ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(WheelSoilContact, NoContactAboveTheGround) {
  WheelState s;
  s.center = {0, 0, kWheel.radius + 0.01};
  const WheelContact c = freshContact(s, plane(0.0), terrain::SoilParameters{});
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
  const WheelContact c = freshContact(s, g, terrain::SoilParameters{});
  ASSERT_TRUE(c.in_contact);
  EXPECT_LE((c.normal - Eigen::Vector3d(-0.18, 0, 1).normalized()).norm(), 1e-9);
  EXPECT_NEAR(c.rolling.dot(c.normal), 0.0, 1e-12);
  EXPECT_GT(c.rolling.x(), 0.9);  // axis +y on ground normal ≈ z: forward is +x
  EXPECT_GT(c.rolling.z(), 0.1);  // … up the slope
  EXPECT_NEAR(c.force.dot(c.normal), c.normal_force,
              1e-6 * c.normal_force);  // at rest: normal only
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
    const WheelContact c = settled(s, g, mud());
    EXPECT_GT(c.rolling_resistance, previous) << z;
    EXPECT_LT(c.force.dot(c.rolling), 0.0) << z;  // it brakes a free-rolling wheel
    previous = c.rolling_resistance;
  }
}

TEST(WheelSoilContact, SteadyTractionRisesWithSlipAndSaturates) {
  // Steady rolling at slip i: the patch's mean shear displacement settles at i·L/2, so the
  // traction is (A·c + W·tan φ)(1 − e^(−iL/2K)): rising with slip, bounded, near the bound at
  // full slip (Janosi–Hanamoto).
  const terrain::HeightField g = plane(0.0);
  const terrain::SoilParameters soil = mud();
  const double z = bekkerStaticSinkage(kWheel, soil, kLoad);
  double previous = 0.0;
  WheelContact c;
  for (double slip : {0.02, 0.05, 0.1, 0.2, 0.4, 0.8, 1.0}) {
    WheelState s;
    s.center = {0, 0, kWheel.radius - z};
    s.velocity = {(1.0 - slip) * 1.0, 0, 0};
    s.spin = 1.0 / kWheel.radius;  // rim speed 1 m/s, driving
    c = settled(s, g, soil);
    EXPECT_NEAR(c.slip, slip, 1e-12);
    const double L = kWheel.radius * std::acos(1.0 - z / kWheel.radius);
    const double expected =
        c.shear_limit * (1.0 - std::exp(-slip * L / (2.0 * soil.shear_modulus)));
    EXPECT_NEAR(c.traction, expected, 1e-6 * c.shear_limit) << slip;
    EXPECT_GT(c.traction, previous) << slip;
    EXPECT_LE(c.traction, c.shear_limit);
    previous = c.traction;
  }
  EXPECT_GT(c.traction, 0.95 * c.shear_limit);
  // Braking (the rim slower than the ground) reverses it.
  WheelState s;
  s.center = {0, 0, kWheel.radius - z};
  s.velocity = {1.0, 0, 0};
  s.spin = 0.5 / kWheel.radius;
  EXPECT_LT(settled(s, g, soil).traction, 0.0);
}

TEST(WheelSoilContact, AStandingPatchKeepsItsShearWithoutCreeping) {
  // Slide 5 mm sideways, then stand: the lateral force stays (a slip-ratio law would drop to 0).
  const terrain::HeightField g = plane(0.0);
  WheelSoilContact patch;
  WheelState s;
  s.center = {0, 0, kWheel.radius - 0.02};
  s.velocity = {0, 0.05, 0};
  WheelContact c;
  for (int k = 0; k < 100; ++k)
    c = patch.update(kWheel, s, g, terrain::SoilParameters{}, ContactOptions{}, kDt);
  s.velocity.setZero();
  for (int k = 0; k < 2000; ++k)
    c = patch.update(kWheel, s, g, terrain::SoilParameters{}, ContactOptions{}, kDt);
  const double K = terrain::SoilParameters{}.shear_modulus;
  EXPECT_NEAR(patch.shearDisplacement().y(), 0.005, 1e-9);
  EXPECT_NEAR(c.lateral_force, -c.shear_limit * (1.0 - std::exp(-0.005 / K)), 1e-6 * c.shear_limit);
  // Lifting the wheel releases it.
  s.center.z() += 0.05;
  patch.update(kWheel, s, g, terrain::SoilParameters{}, ContactOptions{}, kDt);
  EXPECT_EQ(patch.shearDisplacement().norm(), 0.0);
}

TEST(WheelSoilContact, DampingNeverPulls) {
  const terrain::HeightField g = plane(0.0);
  WheelState s;
  s.center = {0, 0, kWheel.radius - 0.02};
  s.velocity = {0, 0, 5.0};  // leaving the ground fast
  EXPECT_GE(freshContact(s, g, terrain::SoilParameters{}).normal_force, 0.0);
  s.velocity = {0, 0, -0.2};  // pressing in
  const double pressing = freshContact(s, g, terrain::SoilParameters{}).normal_force;
  s.velocity = Eigen::Vector3d::Zero();
  EXPECT_GT(pressing, freshContact(s, g, terrain::SoilParameters{}).normal_force);
}

/// Flat ground at 0 with a full-width step up to `height` between x = −1 cm and x = 0: its top
/// corner is the vertex (0, height).
terrain::HeightField stepAtOrigin(double height) {
  terrain::HeightField h(-3, -1, 0.01, 401, 201);
  for (int j = 0; j < h.ny(); ++j)
    for (int i = 0; i < h.nx(); ++i) h.at(i, j) = h.x0() + 0.01 * i > -1e-9 ? height : 0.0;
  return h;
}

TEST(WheelSoilContact, AStepEdgePushesTheWheelBackAndUpBeforeItsCentreGetsThere) {
  // The centre 0.4 m before the edge, 1 cm into the ground below it: the corner is 0.5797 m
  // from the centre, inside the rim by r − 0.5797 = 5 cm. A contact that looks only below the
  // centre finds the 1 cm and nothing of the step.
  const terrain::HeightField g = stepAtOrigin(0.2);
  WheelState s;
  s.center = {-0.4, 0, kWheel.radius - 0.01};
  const Eigen::Vector3d corner(0, 0, 0.2);
  const Patches patches = findPatches(kWheel, s, g);
  ASSERT_EQ(patches.size(), 2u);
  const Eigen::Vector3d to_corner = corner - s.center;
  EXPECT_NEAR(patches[0].penetration, kWheel.radius - to_corner.norm(), 1e-4);
  EXPECT_GT(patches[0].direction.dot(to_corner.normalized()), std::cos(1e-3));
  EXPECT_NEAR(patches[1].penetration, 0.01, 1e-9);  // the ground below, along −z
  EXPECT_NEAR(patches[1].direction.z(), -1.0, 1e-9);

  const WheelContact c = freshContact(s, g, terrain::SoilParameters{});
  EXPECT_EQ(c.patches, 2);
  EXPECT_LT(c.force.x(), 0.0);  // back…
  EXPECT_GT(c.force.z(), 0.0);  // … and up
}

TEST(WheelSoilContact, OnAPlaneThereIsOnePatchAlongMinusTheNormalEvenWithCamber) {
  // 10° grade, the wheel tilted 5° about its rolling direction: the one patch is the rim point
  // whose ray is −n in the wheel plane, its normal the plane's, its sinkage the distance along n.
  const terrain::HeightField g = plane(std::tan(10 * std::numbers::pi / 180));
  const Eigen::Vector3d n = g.normal(0, 0);
  WheelState s;
  s.axis = Eigen::AngleAxisd(5 * std::numbers::pi / 180, Eigen::Vector3d::UnitX()) *
           Eigen::Vector3d::UnitY();
  const Eigen::Vector3d down = -(n - n.dot(s.axis) * s.axis).normalized();
  const double z = 0.03;  // the rim point along `down` this far below the plane, along n
  s.center = -kWheel.radius * down - z * n;
  const Patches patches = findPatches(kWheel, s, g);
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_GT(patches[0].direction.dot(down), std::cos(1e-4));
  EXPECT_LE((patches[0].normal - n).norm(), 1e-9);
  const WheelContact c = freshContact(s, g, terrain::SoilParameters{});
  EXPECT_NEAR(c.sinkage, z, 1e-8);
  EXPECT_EQ(c.patches, 1);
}

}  // namespace
}  // namespace walkex::twin
