// The self-collision constraint's pieces: the sphere covers contain their shapes; the smooth
// minimum over the covers is never above FCL's distance between the URDF's shapes and not far
// below it; its gradient agrees with central differences, near contact too; a state seen again
// gives what a constraint that has not seen it gives, bit for bit.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/constraints.hpp"
#include "walkex/plan/self_collision.hpp"
#include "walkex/plan/sphere_cover.hpp"

namespace walkex::plan {
namespace {

struct Rig {
  model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  CollisionPairs shapes = CollisionPairs::heap(m, m.source());
  CollisionCovers covers = CollisionCovers::of(m, shapes, 0.3);
  PlanKinematics kin{m};
  Grid grid{2, 2.0, m.nu()};
  SelfCollision constraint{grid, kin, covers.covers, covers.pairs, 0.2, 0.005};
  /// The arm's four main joints drawn within their limits, the rest nominal; planner coordinates.
  Eigen::VectorXd randomArm(std::mt19937& rng) const {
    Eigen::VectorXd q = m.nominalConfiguration();
    for (const char* n : {"TURN", "BOOM", "DIPPER", "TELE", "EE_PITCH"}) {
      const model::Joint& j = m.joint(m.jointId(n));
      std::uniform_real_distribution<double> u(j.continuous ? -M_PI : j.limits.lower,
                                               j.continuous ? M_PI : j.limits.upper);
      q[j.q_index] = u(rng);
    }
    return kin.planCoordinates(q);
  }
  double fclClosest(const Eigen::VectorXd& x) const {
    model::Data data(m);
    model::forwardKinematics(m, data, kin.modelConfiguration(x));
    double closest = 1e9;
    for (const auto& [a, b] : shapes.pairs)
      closest = std::min(closest, shapeDistance(data, shapes.shapes[a], shapes.shapes[b]).distance);
    return closest;
  }
};

Rig& rig() {
  static Rig r;
  return r;
}

/// A point on the shape's surface, in the shape's frame.
Eigen::Vector3d surfacePoint(const CollisionShape& s, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::uniform_int_distribution<int> face(0, 5);
  const int f = face(rng);
  if (s.kind == CollisionShape::Kind::kBox) {
    Eigen::Vector3d p(u(rng) * s.size.x(), u(rng) * s.size.y(), u(rng) * s.size.z());
    p[f / 2] = (f % 2 ? 0.5 : -0.5) * s.size[f / 2];
    return p;
  }
  const double angle = 2.0 * M_PI * (u(rng) + 0.5), R = s.size.x(), L = s.size.y();
  if (f < 2)
    return Eigen::Vector3d(R * std::sqrt(u(rng) + 0.5) * std::cos(angle),
                           R * std::sqrt(u(rng) + 0.5) * std::sin(angle), (f ? 0.5 : -0.5) * L);
  return Eigen::Vector3d(R * std::cos(angle), R * std::sin(angle), u(rng) * L);
}

TEST(SphereCover, EveryShapesSurfaceIsInsideItsSpheres) {
  // In the shape's body at the nominal posture (a wheel's cover is in its parent: compare in I).
  Rig& r = rig();
  model::Data data(r.m);
  model::forwardKinematics(r.m, data, r.m.nominalConfiguration());
  std::mt19937 rng(7);
  for (size_t c = 0; c < r.shapes.shapes.size(); ++c) {
    const CollisionShape& s = r.shapes.shapes[c];
    const SphereCover& cover = r.covers.covers[c];
    int outside = 0;
    for (int t = 0; t < 2000; ++t) {
      const Eigen::Vector3d p = data.p_world[s.body] +
                                data.R_world[s.body] * (s.p_body + s.R_body * surfacePoint(s, rng));
      bool inside = false;
      for (const Sphere& sp : cover.spheres)
        inside = inside ||
                 (data.p_world[cover.body] + data.R_world[cover.body] * sp.center - p).norm() <=
                     sp.radius + 1e-9;
      outside += !inside;
    }
    EXPECT_EQ(outside, 0) << s.link;
    for (const SphereCover::Cluster& cl : cover.clusters)
      for (int i = cl.begin; i < cl.end; ++i)
        EXPECT_LE((cover.spheres[i].center - cl.bound.center).norm() + cover.spheres[i].radius,
                  cl.bound.radius + 1e-12)
            << s.link;
  }
}

TEST(SphereCover, AWheelsCoverDoesNotTurnWithItsSpin) {
  Rig& r = rig();
  for (size_t c = 0; c < r.shapes.shapes.size(); ++c) {
    if (r.shapes.shapes[c].link.ends_with("_WHEEL_LINK")) {
      EXPECT_EQ(r.covers.covers[c].body, r.m.body(r.shapes.shapes[c].body).parent)
          << r.shapes.shapes[c].link;
    }
  }
}

TEST(SelfCollision, SmoothDistanceIsAtMostFclsAndNotFarBelow) {
  Rig& r = rig();
  std::mt19937 rng(3);
  double worst_gap = 0.0;
  int near = 0;
  for (int t = 0; t < 300; ++t) {
    const Eigen::VectorXd x = r.randomArm(rng);
    const double fcl = r.fclClosest(x);
    if (fcl <= 0.0) continue;  // FCL reports −1 for overlapping shapes
    r.kin.setState(x);
    const double d = r.constraint.smoothDistance(nullptr);
    EXPECT_LE(d, fcl + 1e-9);
    worst_gap = std::max(worst_gap, fcl - d);
    near += fcl < 0.5;
  }
  RecordProperty("worst_gap_m", std::to_string(worst_gap));
  RecordProperty("near_configurations", std::to_string(near));
  EXPECT_GT(near, 5);
  // Two half-diagonals of a 0.3 m cell (0.26 m each) and log(n)·softness: 0.6 m at most.
  EXPECT_LT(worst_gap, 0.6);
}

TEST(SelfCollision, GradientMatchesCentralDifferences) {
  Rig& r = rig();
  std::mt19937 rng(11);
  const int nx = r.kin.nx();
  int checked = 0;
  for (int t = 0; t < 200 && checked < 25; ++t) {
    const Eigen::VectorXd x = r.randomArm(rng);
    if (r.fclClosest(x) <= 0.05) continue;
    ++checked;
    r.kin.setState(x);
    Eigen::RowVectorXd grad(nx);
    r.constraint.smoothDistance(&grad);
    for (int i = 0; i < nx; ++i) {
      const double h = 1e-6;
      Eigen::VectorXd xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      r.kin.setState(xp);
      const double dp = r.constraint.smoothDistance(nullptr);
      r.kin.setState(xm);
      const double dm = r.constraint.smoothDistance(nullptr);
      const double fd = (dp - dm) / (2 * h);
      EXPECT_NEAR(grad[i], fd, 1e-6 * std::max(1.0, std::abs(fd)))
          << "coordinate " << i << ", configuration " << t;
    }
    // The base's six coordinates move the whole machine: nothing changes.
    EXPECT_LT(grad.head<6>().cwiseAbs().maxCoeff(), 1e-9);
  }
  EXPECT_GE(checked, 20);
}

TEST(SelfCollision, AStateSeenBeforeGivesWhatAFreshConstraintGives) {
  // The near pairs are kept per state: a gradient at a state whose value was asked before (as
  // Ipopt asks), and a value after other states, are those of a constraint seeing it first.
  Rig& r = rig();
  std::mt19937 rng(17);
  std::vector<Eigen::VectorXd> xs;
  for (int t = 0; t < 5; ++t) xs.push_back(r.randomArm(rng));
  const int nx = r.kin.nx();
  for (const Eigen::VectorXd& x : xs) {
    r.kin.setState(x);
    r.constraint.smoothDistance(nullptr);
  }
  for (const Eigen::VectorXd& x : xs) {
    SelfCollision fresh{r.grid, r.kin, r.covers.covers, r.covers.pairs, 0.2, 0.005};
    r.kin.setState(x);
    Eigen::RowVectorXd seen(nx), first(nx);
    const double d_seen = r.constraint.smoothDistance(&seen),
                 d_first = fresh.smoothDistance(&first);
    EXPECT_EQ(d_seen, d_first);
    EXPECT_EQ(seen, first);
  }
}

}  // namespace
}  // namespace walkex::plan
