// The renderer's cameras: chase (behind and above the base, along its heading), side (from its
// left) and top (straight down, heading up the image). All follow the base.
#pragma once

#include <string>

#include <Eigen/Core>

namespace walkex::render {

enum class View { kChase, kSide, kTop };

/// "chase", "side" or "top"; std::invalid_argument naming the word otherwise.
View parseView(const std::string& word);
const char* viewName(View view);

struct Camera {
  Eigen::Vector3d eye, target, up;
  double fov_y_deg = 45.0;
  double near_m = 0.5, far_m = 500.0;
};

/// The camera of `view` for a base at `position` heading `yaw` (rad).
Camera followCamera(View view, const Eigen::Vector3d& position, double yaw);

/// Column-major 4×4 matrices as OpenGL takes them: the view (world → eye) and the projection.
Eigen::Matrix4d viewMatrix(const Camera& c);
Eigen::Matrix4d projectionMatrix(const Camera& c, double aspect);

}  // namespace walkex::render
