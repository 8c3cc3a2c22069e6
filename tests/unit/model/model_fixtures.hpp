// Shared helpers for the model tests: the HEAP model loaded once, random states, and finite
// differences of forward kinematics along the configuration manifold.
#pragma once

#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "walkex/model/configuration.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/model/model.hpp"

namespace walkex::model::test {

inline const Model& heap() {
  static const Model model = loadModel(defaultUrdfPath(), defaultMachinePath());
  return model;
}

/// Velocities of a few tenths: realistic for the machine and large enough to exercise every
/// velocity-product term.
inline Eigen::VectorXd randomVelocity(const Model& model, std::mt19937& rng, double scale = 0.7) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::VectorXd u(model.nu());
  for (int i = 0; i < model.nu(); ++i) u[i] = n(rng);
  return u;
}

/// q ⊞ (direction · t).
inline Eigen::VectorXd along(const Model& model, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& direction, double t) {
  Eigen::VectorXd out(model.nq());
  integrate(model, q, direction, t, out);
  return out;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// HEAP with both PARALLEL joints fixed (no mimic): a tree Bullet simulates exactly as we do.
inline std::string heapWithoutMimics() {
  std::string xml = readText(defaultUrdfPath());
  for (const char* leg : {"LF", "RF"}) {
    const std::string open = std::string("<joint name=\"") + leg + "_PARALLEL\" type=\"revolute\">";
    const size_t at = xml.find(open);
    if (at == std::string::npos) throw std::runtime_error("heap.urdf has no " + open);
    xml.replace(at, open.size(),
                std::string("<joint name=\"") + leg + "_PARALLEL\" type=\"fixed\">");
    const size_t mimic = xml.find("<mimic", at);
    xml.erase(mimic, xml.find("/>", mimic) + 2 - mimic);
  }
  return xml;
}

inline double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

}  // namespace walkex::model::test
