// Self-collision between the arm and the legs / body: FCL distances between convex collision
// shapes (the URDF's boxes and cylinders). Plans are checked with it (at least d_min at every
// control sample). The NLP's constraint is on sphere covers of these shapes instead
// (sphere_cover.hpp, SelfCollision in constraints.hpp): a box pair's distance has kinks where its
// nearest features switch, and its nearest-point gradient failed Ipopt's derivative checker
// (docs/plan-decisions.md). FCL stays inside plan/src (its headers are heavy).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "walkex/interface/reference.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"

namespace walkex::plan {

/// One collision shape of a URDF link, placed in its model body.
struct CollisionShape {
  std::string link;
  int body = -1;
  Eigen::Matrix3d R_body = Eigen::Matrix3d::Identity();  ///< shape frame in the body
  Eigen::Vector3d p_body = Eigen::Vector3d::Zero();
  enum class Kind { kBox, kCylinder } kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: edges; cylinder: (radius, length, –)
};

/// The collision shapes of the named links, from the URDF file; throws naming a link without a
/// box or cylinder collision.
std::vector<CollisionShape> loadCollisionShapes(const model::Model& model,
                                                const std::string& urdf_path,
                                                const std::vector<std::string>& links);

/// The pairs the planner keeps apart: the arm's outer links against the body and the front legs.
struct CollisionPairs {
  std::vector<CollisionShape> shapes;
  std::vector<std::pair<int, int>> pairs;  ///< indices into shapes
  static CollisionPairs heap(const model::Model& model, const std::string& urdf_path);
};

/// Distance and nearest points (in I) of two shapes at the kinematics' current state.
struct PairDistance {
  double distance = 0.0;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
};
PairDistance shapeDistance(const model::Data& data, const CollisionShape& a,
                           const CollisionShape& b);

/// The nearest the pairs come over a sampled motion (FCL; −1 for overlapping shapes): the plan's
/// own check, independent of the NLP's sphere covers.
struct ClosestApproach {
  double distance = 0.0;
  double t = 0.0;
  std::string a, b;  ///< the links
};
ClosestApproach closestApproach(const model::Model& model, const CollisionPairs& pairs,
                                const std::vector<interface::ReferencePoint>& points);

/// The same, one sample at a time, at kinematics the caller has computed (the planner's sampling
/// of its reference has them): add the samples in time order.
class ClosestApproachTracker {
 public:
  explicit ClosestApproachTracker(const CollisionPairs& pairs);
  ~ClosestApproachTracker();
  void add(const model::Data& data, double t);
  const ClosestApproach& result() const { return closest_; }

 private:
  struct Impl;  // FCL's geometries and placements
  const CollisionPairs& pairs_;
  std::unique_ptr<Impl> impl_;
  ClosestApproach closest_;
};

}  // namespace walkex::plan
