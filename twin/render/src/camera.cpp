#include "walkex/render/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace walkex::render {

View parseView(const std::string& word) {
  if (word == "chase") return View::kChase;
  if (word == "side") return View::kSide;
  if (word == "top") return View::kTop;
  throw std::invalid_argument("--view: expected chase, side or top, got '" + word + "'");
}

const char* viewName(View view) {
  switch (view) {
    case View::kChase:
      return "chase";
    case View::kSide:
      return "side";
    case View::kTop:
      return "top";
  }
  return "?";
}

Camera followCamera(View view, const Eigen::Vector3d& position, double yaw) {
  const Eigen::Vector3d ahead(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d left(-std::sin(yaw), std::cos(yaw), 0.0);
  Camera c;
  c.target = position + Eigen::Vector3d(0, 0, 0.5);
  c.up = Eigen::Vector3d::UnitZ();
  switch (view) {
    case View::kChase:  // behind and above: the machine and the ground ahead of it
      c.eye = c.target - 13.0 * ahead + 2.0 * left + Eigen::Vector3d(0, 0, 6.0);
      break;
    case View::kSide:  // from the left, level with the body
      c.eye = c.target + 16.0 * left + Eigen::Vector3d(0, 0, 1.5);
      break;
    case View::kTop:  // straight down, heading up the image
      c.eye = c.target + Eigen::Vector3d(0, 0, 28.0);
      c.up = ahead;
      break;
  }
  return c;
}

Eigen::Matrix4d viewMatrix(const Camera& c) {
  const Eigen::Vector3d f = (c.target - c.eye).normalized();
  const Eigen::Vector3d s = f.cross(c.up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(c.eye);
  m(1, 3) = -u.dot(c.eye);
  m(2, 3) = f.dot(c.eye);
  return m;
}

Eigen::Matrix4d projectionMatrix(const Camera& c, double aspect) {
  const double t = 1.0 / std::tan(0.5 * c.fov_y_deg * M_PI / 180.0);
  const double n = c.near_m, f = c.far_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2.0 * f * n / (n - f);
  p(3, 2) = -1.0;
  return p;
}

}  // namespace walkex::render
