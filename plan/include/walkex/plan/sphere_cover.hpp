// Spheres covering a collision shape, for a self-collision distance that is smooth in the joints.
// The distance between two boxes has a kink wherever their nearest features switch (parallel
// faces, as the arm's and the body's are near the nominal posture), so its gradient from nearest
// points fails a derivative check; the distance between two spheres, |c_a − c_b| − r_a − r_b, is
// smooth wherever the centres differ. The cover is conservative: the shape lies inside the union
// of its spheres, so any distance between covers is at most the distance between the shapes.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "walkex/model/model.hpp"
#include "walkex/plan/self_collision.hpp"

namespace walkex::plan {

struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< in the cover's body
  double radius = 0.0;
};

/// The spheres of one shape, all on one body, in clusters of neighbouring cells, each with a
/// sphere bounding it, and a sphere bounding them all (for a broad phase).
struct SphereCover {
  struct Cluster {
    Sphere bound;
    int begin = 0, end = 0;  ///< its spheres: [begin, end)
  };
  int body = -1;
  std::vector<Sphere> spheres;
  std::vector<Cluster> clusters;
  Sphere bound;
};

/// Cells of about `cell` (m) along each edge of the shape's box (a cylinder's: its bounding box),
/// a sphere through the corners of each cell that meets the shape's surface. Cells wholly inside
/// are left out: the planner keeps shapes apart from a separated start, so the surface is what can
/// touch. A cylinder turning about its own axis on a continuous joint (a wheel) is covered in the
/// parent body: it is the same solid at every spin angle, and its cover then is too. Clusters:
/// blocks of up to 3 × 3 × 3 cells.
SphereCover coverShape(const model::Model& model, const CollisionShape& shape, double cell);

/// A point fixed on a body, in the body's frame.
struct BodyPoint {
  int body = -1;
  Eigen::Vector3d local = Eigen::Vector3d::Zero();
};

/// The covers of a set of shapes and the pairs (indices into covers) kept apart.
struct CollisionCovers {
  std::vector<SphereCover> covers;
  std::vector<std::pair<int, int>> pairs;
  /// The corners of the body's, the cabin's and the arm's shapes (those on no leg; a cylinder's
  /// bounding box): what must stay above the ground (BodyClearance).
  std::vector<BodyPoint> ground_points;
  static CollisionCovers of(const model::Model& model, const CollisionPairs& shapes, double cell);
};

}  // namespace walkex::plan
