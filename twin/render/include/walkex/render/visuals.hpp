// The machine's looks: the URDF's <visual> boxes, cylinders and spheres, each on the model frame
// of its link (every URDF link is a frame of the model, fixed links included).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "walkex/model/model.hpp"

namespace walkex::render {

struct Visual {
  enum class Shape { kBox, kCylinder, kSphere };
  Shape shape = Shape::kBox;
  int frame = -1;  ///< model frame of its link
  /// box: full extents; cylinder: (radius, radius, length along its z); sphere: (r, r, r).
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< in the link's frame
  bool wheel = false;                                        ///< a wheel's cylinder (drawn dark)
};

/// Every box, cylinder and sphere visual of the URDF at `urdf_path` (meshes are left out);
/// std::runtime_error naming the file when it cannot be read or parsed.
std::vector<Visual> loadVisuals(const model::Model& model, const std::string& urdf_path);

}  // namespace walkex::render
