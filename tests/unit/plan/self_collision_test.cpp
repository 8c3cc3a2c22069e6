// The plans' self-collision check: FCL distances between the URDF's collision shapes, against an
// oracle (the box–box distance along one axis). The NLP's constraint on sphere covers is tested in
// self_collision_constraint_test.cpp.
#include <random>

#include <gtest/gtest.h>

#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/self_collision.hpp"

namespace walkex::plan {
namespace {

const model::Model& heap() {
  static const model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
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
    EXPECT_NEAR((d.b - d.a).norm(), d.distance, 1e-6) << pairs.shapes[a].link << " – " << pairs.shapes[b].link;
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

}  // namespace
}  // namespace walkex::plan
