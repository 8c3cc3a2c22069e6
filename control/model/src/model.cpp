#include "walkex/model/model.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace walkex::model {

double Model::wheelRadius() const {
  if (wheel_radius_.empty()) throw std::logic_error(name_ + ": the model has no wheels");
  double sum = 0.0;
  for (double r : wheel_radius_) sum += r;
  return sum / static_cast<double>(wheel_radius_.size());
}

Model Model::withPhysicalParameters(const std::vector<BodyInertial>& inertials,
                                    const std::vector<double>& wheel_radii) const {
  if (inertials.size() != bodies_.size() || wheel_radii.size() != wheel_radius_.size())
    throw std::invalid_argument(name_ + ": expected " + std::to_string(bodies_.size()) +
                                " bodies and " + std::to_string(wheel_radius_.size()) +
                                " wheel radii");
  Model out = *this;
  out.total_mass_ = 0.0;
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const BodyInertial& b = inertials[i];
    const std::string who = "body '" + bodies_[i].name + "': ";
    if (!(std::isfinite(b.mass) && b.mass > 0.0) && !(b.mass == 0.0 && bodies_[i].mass == 0.0))
      throw std::invalid_argument(who + "expected a positive mass, got " + std::to_string(b.mass));
    if (!b.com.allFinite() || !b.inertia_com.allFinite())
      throw std::invalid_argument(who + "expected a finite centre of mass and inertia");
    if ((b.inertia_com - b.inertia_com.transpose()).cwiseAbs().maxCoeff() >
        1e-9 * std::max(1.0, b.inertia_com.cwiseAbs().maxCoeff()))
      throw std::invalid_argument(who + "expected a symmetric inertia");
    if (b.mass > 0.0) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(b.inertia_com, Eigen::EigenvaluesOnly);
      if (!(es.eigenvalues().minCoeff() > 0.0))
        throw std::invalid_argument(who + "expected a positive-definite inertia");
    }
    Body& to = out.bodies_[i];
    to.mass = b.mass;
    to.com = b.com;
    to.inertia_com = b.inertia_com;
    out.total_mass_ += b.mass;
  }
  for (size_t l = 0; l < wheel_radii.size(); ++l) {
    if (!(std::isfinite(wheel_radii[l]) && wheel_radii[l] > 0.0))
      throw std::invalid_argument(std::string("wheel ") + kLegNames[l] +
                                  ": expected a positive radius, got " +
                                  std::to_string(wheel_radii[l]));
    out.wheel_radius_[l] = wheel_radii[l];
  }
  return out;
}
namespace {

template <typename T>
int findByName(const std::vector<T>& items, std::string_view name) {
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return -1;
}

template <typename T>
int requireByName(const std::vector<T>& items, std::string_view name, const char* what,
                  const std::string& model) {
  const int i = findByName(items, name);
  if (i < 0)
    throw std::out_of_range(std::string("model '") + model + "' has no " + what + " named '" +
                            std::string(name) + "'");
  return i;
}

}  // namespace

int Model::jointId(std::string_view name) const {
  return requireByName(joints_, name, "joint", name_);
}
int Model::frameId(std::string_view name) const {
  return requireByName(frames_, name, "frame", name_);
}
int Model::bodyId(std::string_view name) const {
  return requireByName(bodies_, name, "body", name_);
}
bool Model::hasJoint(std::string_view name) const { return findByName(joints_, name) >= 0; }
bool Model::hasFrame(std::string_view name) const { return findByName(frames_, name) >= 0; }

}  // namespace walkex::model
