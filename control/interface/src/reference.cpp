#include "walkex/interface/reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace walkex::interface {

ReferencePoint::ReferencePoint(const model::Model& model)
    : q(model.nominalConfiguration().size() == model.nq() ? model.nominalConfiguration()
                                                          : Eigen::VectorXd::Zero(model.nq())),
      u(Eigen::VectorXd::Zero(model.nu())) {
  for (int l = 0; l < kLegs; ++l) wheel_position[l] = wheel_velocity[l] = Eigen::Vector3d::Zero();
}

Reference::Reference(double t0, double dt, std::vector<ReferencePoint> points)
    : t0_(t0), dt_(dt), points_(std::move(points)) {
  if (!(dt > 0.0)) throw std::invalid_argument("Reference: expected a positive period");
  for (size_t k = 0; k < points_.size(); ++k)
    points_[k].t = points_[k].plan_t = t0 + dt * static_cast<double>(k);
  drive_ = std::all_of(points_.begin(), points_.end(), [](const ReferencePoint& p) {
    return std::all_of(p.stance.begin(), p.stance.end(), [](bool b) { return b; });
  });
  for (ReferencePoint& p : points_) p.drive = drive_;
}

void Reference::sample(double t, ReferencePoint& out) const {
  if (points_.empty()) throw std::logic_error("Reference::sample: empty reference");
  const double s = std::clamp((t - t0_) / dt_, 0.0, static_cast<double>(points_.size() - 1));
  const size_t k = std::min(static_cast<size_t>(s), points_.size() - 1);
  const size_t k1 = std::min(k + 1, points_.size() - 1);
  const double a = s - static_cast<double>(k);
  const ReferencePoint& p0 = points_[k];
  const ReferencePoint& p1 = points_[k1];
  out.t = out.plan_t = t;
  out.pace = 1.0;
  out.drive = drive_;
  out.q = (1.0 - a) * p0.q + a * p1.q;
  const Eigen::Quaterniond q0 = model::baseQuaternion(p0.q), q1 = model::baseQuaternion(p1.q);
  out.q.segment<4>(3) = q0.slerp(a, q1).coeffs();
  out.u = (1.0 - a) * p0.u + a * p1.u;
  for (int l = 0; l < kLegs; ++l) {
    out.wheel_position[l] = (1.0 - a) * p0.wheel_position[l] + a * p1.wheel_position[l];
    out.wheel_velocity[l] = (1.0 - a) * p0.wheel_velocity[l] + a * p1.wheel_velocity[l];
    out.stance[l] = a < 0.5 ? p0.stance[l] : p1.stance[l];  // a schedule switches at a sample
  }
  out.shovel_position = (1.0 - a) * p0.shovel_position + a * p1.shovel_position;
  out.shovel_orientation = p0.shovel_orientation.slerp(a, p1.shovel_orientation);
  out.shovel_twist = (1.0 - a) * p0.shovel_twist + a * p1.shovel_twist;
}

}  // namespace walkex::interface
