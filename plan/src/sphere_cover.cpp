#include "walkex/plan/sphere_cover.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace walkex::plan {
namespace {

/// The cylinder's axis (its frame's z) lies on the body's joint axis through the joint origin — to
/// 1e-4 (rad, m): URDF files give π/2 as 1.5708.
bool spinsAboutItsAxis(const model::Model& model, const CollisionShape& s) {
  if (s.kind != CollisionShape::Kind::kCylinder || s.body <= 0) return false;
  const model::Body& b = model.body(s.body);
  if (b.joint < 0 || !model.joint(b.joint).continuous ||
      b.joint_type != model::JointType::kRevolute)
    return false;
  const Eigen::Vector3d axis = s.R_body.col(2);
  return axis.cross(b.axis).norm() < 1e-4 && s.p_body.cross(b.axis).norm() < 1e-4;
}

}  // namespace

SphereCover coverShape(const model::Model& model, const CollisionShape& shape, double cell) {
  if (!(cell > 0.0)) throw std::invalid_argument("plan: a sphere cover needs a positive cell size");
  const bool cylinder = shape.kind == CollisionShape::Kind::kCylinder;
  const Eigen::Vector3d edges =
      cylinder ? Eigen::Vector3d(2 * shape.size.x(), 2 * shape.size.x(), shape.size.y())
               : shape.size;
  Eigen::Vector3i n;
  Eigen::Vector3d d;
  for (int a = 0; a < 3; ++a) {
    n[a] = std::max(1, static_cast<int>(std::ceil(edges[a] / cell - 1e-9)));
    d[a] = edges[a] / n[a];
  }
  const double r = 0.5 * d.norm();
  SphereCover c;
  c.body = shape.body;
  Eigen::Matrix3d R = shape.R_body;
  Eigen::Vector3d p = shape.p_body;
  if (spinsAboutItsAxis(model, shape)) {  // the same solid in the parent, at the joint's zero
    const model::Body& b = model.body(shape.body);
    c.body = b.parent;
    R = b.R_parent_joint * R;
    p = b.p_parent_joint + b.R_parent_joint * p;
  }
  const auto boundOf = [](const std::vector<Sphere>& all, int begin, int end) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int s = begin; s < end; ++s) centre += all[s].center;
    centre /= static_cast<double>(end - begin);
    double radius = 0.0;
    for (int s = begin; s < end; ++s)
      radius = std::max(radius, (all[s].center - centre).norm() + all[s].radius);
    return Sphere{centre, radius};
  };
  constexpr int kBlock = 3;
  for (int bi = 0; bi < n.x(); bi += kBlock)
    for (int bj = 0; bj < n.y(); bj += kBlock)
      for (int bk = 0; bk < n.z(); bk += kBlock) {
        const int begin = static_cast<int>(c.spheres.size());
        for (int i = bi; i < std::min(n.x(), bi + kBlock); ++i)
          for (int j = bj; j < std::min(n.y(), bj + kBlock); ++j)
            for (int k = bk; k < std::min(n.z(), bk + kBlock); ++k) {
              const Eigen::Vector3d lo = -0.5 * edges +
                                         Eigen::Vector3d(i * d.x(), j * d.y(), k * d.z()),
                                    hi = lo + d;
              bool meets_surface;
              if (cylinder) {
                // The cell's xy rectangle against the disc: nearest and farthest points from the
                // axis.
                const double R0 = shape.size.x();
                const Eigen::Vector2d near(std::clamp(0.0, lo.x(), hi.x()),
                                           std::clamp(0.0, lo.y(), hi.y()));
                const Eigen::Vector2d far(std::max(std::abs(lo.x()), std::abs(hi.x())),
                                          std::max(std::abs(lo.y()), std::abs(hi.y())));
                if (near.norm() >= R0) continue;  // outside the solid
                meets_surface =
                    far.norm() > R0 || k == 0 || k == n.z() - 1;  // the side or an end cap
              } else {
                meets_surface = i == 0 || j == 0 || k == 0 || i == n.x() - 1 || j == n.y() - 1 ||
                                k == n.z() - 1;
              }
              if (meets_surface) c.spheres.push_back({p + R * (0.5 * (lo + hi)), r});
            }
        const int end = static_cast<int>(c.spheres.size());
        if (end > begin) c.clusters.push_back({boundOf(c.spheres, begin, end), begin, end});
      }
  c.bound = boundOf(c.spheres, 0, static_cast<int>(c.spheres.size()));
  return c;
}

CollisionCovers CollisionCovers::of(const model::Model& model, const CollisionPairs& shapes,
                                    double cell) {
  CollisionCovers c;
  for (const CollisionShape& s : shapes.shapes) c.covers.push_back(coverShape(model, s, cell));
  c.pairs = shapes.pairs;
  for (const CollisionShape& s : shapes.shapes) {
    const model::Body& b = model.body(s.body);
    if (b.joint >= 0 && model.joint(b.joint).leg >= 0) continue;
    const Eigen::Vector3d half = s.kind == CollisionShape::Kind::kBox
                                     ? Eigen::Vector3d(0.5 * s.size)
                                     : Eigen::Vector3d(s.size.x(), s.size.x(), 0.5 * s.size.y());
    for (int x = -1; x <= 1; x += 2)
      for (int y = -1; y <= 1; y += 2)
        for (int z = -1; z <= 1; z += 2)
          c.ground_points.push_back(
              {s.body, s.p_body + s.R_body * Eigen::Vector3d(x, y, z).cwiseProduct(half)});
  }
  return c;
}

}  // namespace walkex::plan
