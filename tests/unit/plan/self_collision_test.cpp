// The plans' self-collision check: FCL distances between the URDF's collision shapes, against an
// oracle (the box–box distance along one axis). The NLP's constraint on sphere covers is tested in
// self_collision_constraint_test.cpp.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/self_collision.hpp"

namespace walkex::plan {
namespace {

const model::Model& heap() {
  static const model::Model m =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return m;
}

TEST(SelfCollision, NominalPostureIsClearAndDistancesAreRight) {
  const model::Model& m = heap();
  const CollisionPairs pairs = CollisionPairs::heap(m, model::defaultUrdfPath());
  ASSERT_EQ(pairs.pairs.size(), 24u);
  model::Data data(m);
  model::forwardKinematics(m, data, m.nominalConfiguration());
  double closest = 1e9;
  for (const auto& [a, b] : pairs.pairs) {
    const PairDistance d = shapeDistance(data, pairs.shapes[a], pairs.shapes[b]);
    closest = std::min(closest, d.distance);
    // The nearest points are as far apart as the distance says.
    EXPECT_NEAR((d.b - d.a).norm(), d.distance, 1e-6)
        << pairs.shapes[a].link << " – " << pairs.shapes[b].link;
  }
  RecordProperty("closest_m", std::to_string(closest));
  EXPECT_GT(closest, 0.1);
}

TEST(SelfCollision, TwoBoxesApartAlongXAreTheirGapApart) {
  // Axis-aligned unit boxes on the base body, one shifted by 3 m along x: 2 m apart.
  const model::Model& m = heap();
  model::Data data(m);
  model::forwardKinematics(m, data, m.nominalConfiguration());
  CollisionShape a, b;
  a.body = b.body = 0;
  a.size = b.size = Eigen::Vector3d::Ones();
  b.p_body = Eigen::Vector3d(3.0, 0.0, 0.0);
  EXPECT_NEAR(shapeDistance(data, a, b).distance, 2.0, 1e-9);
}

TEST(SelfCollision, TheClosestApproachOverAPlanIsEveryPairsAtEverySample) {
  // closestApproach skips a pair at a sample where its bounding spheres are at least the minimum
  // so far apart: against the brute force over every pair and sample, on random postures of the
  // arm's main joints that keep it clear of the body and the front legs (FCL gives -1 for any
  // overlap, so overlapping postures would all tie).
  const model::Model& m = heap();
  const CollisionPairs pairs = CollisionPairs::heap(m, model::defaultUrdfPath());
  std::mt19937 rng(7);
  std::vector<interface::ReferencePoint> points;
  std::vector<double> owns;  // each posture's own closest pair
  model::Data check(m);
  while (points.size() < 400) {
    const int i = static_cast<int>(points.size());
    interface::ReferencePoint p(m);
    p.t = 0.01 * i;
    p.q = m.nominalConfiguration();
    for (const char* n : {"TURN", "BOOM", "DIPPER", "TELE", "EE_PITCH"}) {
      const model::Joint& j = m.joint(m.jointId(n));
      std::uniform_real_distribution<double> u(j.continuous ? -M_PI : j.limits.lower,
                                               j.continuous ? M_PI : j.limits.upper);
      p.q[j.q_index] = u(rng);
    }
    model::forwardKinematics(m, check, p.q);
    double own = 1e9;
    for (const auto& [a, b] : pairs.pairs)
      own = std::min(own, shapeDistance(check, pairs.shapes[a], pairs.shapes[b]).distance);
    if (own > 0.0) points.push_back(p), owns.push_back(own);
  }
  // The nearest posture second, after the next nearest: the minimum so far is then just above
  // the one to find when its sample comes, where a wrong skip would miss it.
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return owns[i] < owns[j]; });
  std::swap(order[0], order[1]);
  std::vector<interface::ReferencePoint> sorted;
  for (std::size_t i : order) sorted.push_back(points[i]);
  points = sorted;
  for (const std::size_t count : {std::size_t{1}, std::size_t{2}, std::size_t{40}, points.size()}) {
    const std::vector<interface::ReferencePoint> some(points.begin(),
                                                      points.begin() + static_cast<long>(count));
    double best = 1e9, at = -1.0;
    std::string la, lb;
    model::Data data(m);
    for (const auto& p : some) {
      model::forwardKinematics(m, data, p.q);
      for (const auto& [a, b] : pairs.pairs) {
        const double d = shapeDistance(data, pairs.shapes[a], pairs.shapes[b]).distance;
        if (d < best) best = d, at = p.t, la = pairs.shapes[a].link, lb = pairs.shapes[b].link;
      }
    }
    const ClosestApproach c = closestApproach(m, pairs, some);
    EXPECT_NEAR(c.distance, best, 1e-12) << count;
    EXPECT_EQ(c.t, at) << count;
    EXPECT_EQ(c.a, la) << count;
    EXPECT_EQ(c.b, lb) << count;
    if (count == points.size()) RecordProperty("closest_m", std::to_string(best));
    EXPECT_GT(best, 0.0);
  }
}

TEST(SelfCollision, TheClosestApproachAlongASmoothMotionIsEveryPairsAtEverySample) {
  // A smooth motion, where closestApproach's other bound (FCL's distance at the last sample it
  // ran, less how far the shapes can have moved since) skips most samples: the arm swept from
  // one clear posture towards the front legs and back, at control-rate steps, against the brute
  // force; both halves, so that the minimum is found early and then only matched.
  const model::Model& m = heap();
  const CollisionPairs pairs = CollisionPairs::heap(m, model::defaultUrdfPath());
  const auto joint = [&](const char* n) { return m.joint(m.jointId(n)).q_index; };
  std::vector<interface::ReferencePoint> points;
  for (int i = 0; i <= 600; ++i) {
    const double s = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / 600.0);  // 0 → 1 → 0
    interface::ReferencePoint p(m);
    p.t = 0.01 * i;
    p.q = m.nominalConfiguration();
    p.q[joint("TURN")] = 0.6 * s;
    p.q[joint("BOOM")] += 0.5 * s;
    p.q[joint("DIPPER")] += 0.3 * s;
    points.push_back(p);
  }
  double best = 1e9, at = -1.0;
  model::Data data(m);
  for (const auto& p : points) {
    model::forwardKinematics(m, data, p.q);
    for (const auto& [a, b] : pairs.pairs) {
      const double d = shapeDistance(data, pairs.shapes[a], pairs.shapes[b]).distance;
      if (d < best) best = d, at = p.t;
    }
  }
  ASSERT_GT(best, 0.0) << "the motion is meant to stay clear";
  const ClosestApproach c = closestApproach(m, pairs, points);
  EXPECT_NEAR(c.distance, best, 1e-12);
  EXPECT_EQ(c.t, at);
  RecordProperty("closest_m", std::to_string(best));
}

}  // namespace
}  // namespace walkex::plan
