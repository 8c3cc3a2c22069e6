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
    : Reference(t0, dt, std::move(points), -1) {}

Reference::Reference(double t0, double dt, std::vector<ReferencePoint> points, long end_index,
                     long period)
    : t0_(t0), dt_(dt), end_index_(end_index), period_(period), points_(std::move(points)) {
  if (!(dt > 0.0)) throw std::invalid_argument("Reference: expected a positive period");
  const long n = static_cast<long>(points_.size());
  if (end_index_ < 0) end_index_ = std::max(0L, n - 1);  // the delegating constructor: its last
  if (n > 0 && end_index_ < n - 1)
    throw std::invalid_argument("Reference: its end comes before its last point");
  if (period < 0 || (period > 0 && n < period + 1))
    throw std::invalid_argument("Reference: a period needs period + 1 points");
  for (size_t k = 0; k < points_.size(); ++k)
    points_[k].t = points_[k].plan_t = t0 + dt * static_cast<double>(k);
  drive_ = std::all_of(points_.begin(), points_.end(), [](const ReferencePoint& p) {
    return std::all_of(p.stance.begin(), p.stance.end(), [](bool b) { return b; });
  });
  for (ReferencePoint& p : points_) p.drive = drive_;
}

const ReferencePoint& Reference::sampleAt(long k) const {
  if (k < 0 || k >= sampleCount()) throw std::out_of_range("Reference::sampleAt: off its grid");
  const long last = static_cast<long>(points_.size()) - 1;
  if (k <= last) return points_[static_cast<size_t>(k)];
  return period_ > 0 ? points_[static_cast<size_t>(k % period_)] : points_.back();
}

void Reference::sample(double t, ReferencePoint& out) const {
  if (points_.empty()) throw std::logic_error("Reference::sample: empty reference");
  // The index on the whole reference, then on its points: past the last one, the last (held)
  // or the same phase of the first period. Interpolating between two copies of the held point
  // gives what a reference sampled to its end would.
  double s = std::clamp((t - t0_) / dt_, 0.0, static_cast<double>(end_index_));
  const size_t last = points_.size() - 1;
  if (period_ > 0 && s > static_cast<double>(last)) s = std::fmod(s, static_cast<double>(period_));
  const double whole = std::floor(s);
  const double a = s - whole;
  const size_t k = std::min(static_cast<size_t>(whole), last);
  const size_t k1 = std::min(static_cast<size_t>(whole) + 1, last);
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
