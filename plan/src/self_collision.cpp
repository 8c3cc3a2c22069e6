#include "walkex/plan/self_collision.hpp"

#include "walkex/model/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fcl/narrowphase/distance.h>
#include <urdf_parser/urdf_parser.h>

namespace walkex::plan {
namespace {

std::shared_ptr<fcl::CollisionGeometryd> geometry(const CollisionShape& s) {
  if (s.kind == CollisionShape::Kind::kBox)
    return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
  return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
}

fcl::Transform3d placement(const model::Data& data, const CollisionShape& s) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = data.R_world[s.body] * s.R_body;
  T.translation() = data.p_world[s.body] + data.R_world[s.body] * s.p_body;
  return T;
}

}  // namespace

std::vector<CollisionShape> loadCollisionShapes(const model::Model& model,
                                                const std::string& urdf_path,
                                                const std::vector<std::string>& links) {
  std::ifstream in(urdf_path);
  std::stringstream ss;
  ss << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(ss.str());
  if (!urdf)
    throw std::runtime_error(urdf_path + ": not a URDF the collision shapes can be read from");
  std::vector<CollisionShape> out;
  for (const std::string& name : links) {
    const urdf::LinkConstSharedPtr link = urdf->getLink(name);
    if (!link || !link->collision || !link->collision->geometry)
      throw std::runtime_error(urdf_path + ": link " + name + ": no collision geometry");
    CollisionShape s;
    s.link = name;
    const model::Frame& f = model.frame(model.frameId(name));
    s.body = f.body;
    const urdf::Pose& o = link->collision->origin;
    double qx, qy, qz, qw;
    o.rotation.getQuaternion(qx, qy, qz, qw);
    const Eigen::Matrix3d R_link = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
    s.R_body = f.R_body_frame * R_link;
    s.p_body =
        f.p_body_frame + f.R_body_frame * Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
    if (const auto* box = dynamic_cast<const urdf::Box*>(link->collision->geometry.get())) {
      s.kind = CollisionShape::Kind::kBox;
      s.size = Eigen::Vector3d(box->dim.x, box->dim.y, box->dim.z);
    } else if (const auto* cyl =
                   dynamic_cast<const urdf::Cylinder*>(link->collision->geometry.get())) {
      s.kind = CollisionShape::Kind::kCylinder;
      s.size = Eigen::Vector3d(cyl->radius, cyl->length, 0.0);
    } else {
      throw std::runtime_error(urdf_path + ": link " + name +
                               ": collision geometry is not a box or a cylinder");
    }
    out.push_back(s);
  }
  return out;
}

CollisionPairs CollisionPairs::heap(const model::Model& model, const std::string& urdf_path) {
  const std::vector<std::string> arm = {"DIPPER_LINK", "TELE_LINK", "SHOVEL"};
  const std::vector<std::string> rest = {"BASE",          "CABIN",         "LF_HFE_LINK",
                                         "LF_STEER_LINK", "LF_WHEEL_LINK", "RF_HFE_LINK",
                                         "RF_STEER_LINK", "RF_WHEEL_LINK"};
  std::vector<std::string> all = arm;
  all.insert(all.end(), rest.begin(), rest.end());
  CollisionPairs p;
  p.shapes = loadCollisionShapes(model, urdf_path, all);
  for (size_t a = 0; a < arm.size(); ++a)
    for (size_t b = 0; b < rest.size(); ++b)
      p.pairs.emplace_back(static_cast<int>(a), static_cast<int>(arm.size() + b));
  return p;
}

PairDistance shapeDistance(const model::Data& data, const CollisionShape& a,
                           const CollisionShape& b) {
  const auto ga = geometry(a), gb = geometry(b);
  fcl::DistanceRequestd request(true);  // with the nearest points
  fcl::DistanceResultd result;
  fcl::distance(ga.get(), placement(data, a), gb.get(), placement(data, b), request, result);
  PairDistance d;
  d.distance = result.min_distance;
  d.a = result.nearest_points[0];
  d.b = result.nearest_points[1];
  return d;
}

// FCL only where it can lower the minimum. Two lower bounds of a pair's distance: its bounding
// spheres' gap (about the shapes' centres), and FCL's distance where it last ran less how far the
// two shapes' points can have moved since (per shape and sample |Δt| + ‖ΔR‖_F r, r its bounding
// radius: ‖ΔR p‖ ≤ ‖ΔR‖_F |p|). A pair with either at least the minimum so far is skipped
// there. The same minimum as every pair at every sample (SelfCollision.TheClosestApproach…), in
// a fraction of the FCL calls.
struct ClosestApproachTracker::Impl {
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geometries;
  std::vector<double> radius, moved, since;
  std::vector<fcl::Transform3d> placed, before;
  bool first = true;
};

ClosestApproachTracker::ClosestApproachTracker(const CollisionPairs& pairs)
    : pairs_(pairs), impl_(std::make_unique<Impl>()) {
  const std::size_t n = pairs.shapes.size();
  impl_->geometries.resize(n);
  impl_->radius.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const CollisionShape& s = pairs.shapes[i];
    impl_->geometries[i] = geometry(s);
    impl_->radius[i] = s.kind == CollisionShape::Kind::kBox
                           ? 0.5 * s.size.norm()
                           : std::hypot(s.size.x(), 0.5 * s.size.y());
  }
  impl_->moved.assign(n, 0.0);
  impl_->since.assign(pairs.pairs.size(), -std::numeric_limits<double>::infinity());
  impl_->placed.resize(n);
  impl_->before.resize(n);
  closest_.distance = std::numeric_limits<double>::infinity();
}

ClosestApproachTracker::~ClosestApproachTracker() = default;

void ClosestApproachTracker::add(const model::Data& data, double t) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < pairs_.shapes.size(); ++i) {
    m.placed[i] = placement(data, pairs_.shapes[i]);
    if (!m.first)
      m.moved[i] = (m.placed[i].translation() - m.before[i].translation()).norm() +
                   (m.placed[i].linear() - m.before[i].linear()).norm() * m.radius[i];
  }
  for (std::size_t q = 0; q < pairs_.pairs.size(); ++q) {
    const auto [a, b] = pairs_.pairs[q];
    m.since[q] -= m.moved[a] + m.moved[b];
    const double apart =
        (m.placed[a].translation() - m.placed[b].translation()).norm() - m.radius[a] - m.radius[b];
    if (std::max(apart, m.since[q]) >= closest_.distance) continue;
    fcl::DistanceRequestd request(true);
    fcl::DistanceResultd result;
    fcl::distance(m.geometries[a].get(), m.placed[a], m.geometries[b].get(), m.placed[b], request,
                  result);
    m.since[q] = result.min_distance;
    if (result.min_distance < closest_.distance)
      closest_ = {result.min_distance, t, pairs_.shapes[a].link, pairs_.shapes[b].link};
  }
  m.before.swap(m.placed);
  m.first = false;
}

ClosestApproach closestApproach(const model::Model& model, const CollisionPairs& pairs,
                                const std::vector<interface::ReferencePoint>& points) {
  ClosestApproachTracker tracker(pairs);
  model::Data data(model);
  for (const interface::ReferencePoint& p : points) {
    model::forwardKinematics(model, data, p.q);
    tracker.add(data, p.t);
  }
  return tracker.result();
}

}  // namespace walkex::plan
