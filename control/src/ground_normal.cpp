#include "walkex/control/ground_normal.hpp"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "walkex/common/check.hpp"

namespace walkex::control {

GroundNormal::GroundNormal(GroundNormalOptions options) : o_(options) {
  WALKEX_THROW_UNLESS(std::isfinite(o_.filter_s) && o_.filter_s >= 0.0,
                      "ground normal filter time " + std::to_string(o_.filter_s));
  WALKEX_THROW_UNLESS(std::isfinite(o_.max_tilt) && o_.max_tilt > 0.0,
                      "ground normal max tilt " + std::to_string(o_.max_tilt));
}

std::optional<Eigen::Vector3d> GroundNormal::fit(
    const std::array<Eigen::Vector3d, interface::kLegs>& centres,
    const std::array<bool, interface::kLegs>& stance) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (int l = 0; l < interface::kLegs; ++l) {
    if (!stance[l]) continue;
    if (!centres[l].allFinite()) return std::nullopt;
    mean += centres[l];
    ++n;
  }
  if (n < 3) return std::nullopt;
  mean /= n;
  // About the mean: [Σ dx², Σ dx dy; Σ dx dy, Σ dy²] [b; c] = [Σ dx dz; Σ dy dz].
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d r = Eigen::Vector2d::Zero();
  for (int l = 0; l < interface::kLegs; ++l) {
    if (!stance[l]) continue;
    const Eigen::Vector3d d = centres[l] - mean;
    A += d.head<2>() * d.head<2>().transpose();
    r += d.head<2>() * d.z();
  }
  // Collinear wheels (or all in one place) leave the plane's tilt across their line unknown.
  constexpr double kMinArea2 = 1e-2;  // m⁴: det of the spread, ≈ (0.1 m² of polygon)²
  if (!(A.determinant() > kMinArea2)) return std::nullopt;
  const Eigen::Vector2d bc = A.ldlt().solve(r);
  return Eigen::Vector3d(-bc.x(), -bc.y(), 1.0).normalized();
}

const Eigen::Vector3d& GroundNormal::update(
    const std::array<Eigen::Vector3d, interface::kLegs>& centres,
    const std::array<bool, interface::kLegs>& stance, double dt) {
  if (!o_.enabled) return n_;
  const std::optional<Eigen::Vector3d> f = fit(centres, stance);
  if (!f || std::acos(std::min(1.0, f->z())) > o_.max_tilt) return n_;
  if (!started_ || !(dt > 0.0)) {
    if (!started_) n_ = *f;
    started_ = true;
    return n_;
  }
  const double a = dt / (dt + o_.filter_s);
  n_ = (n_ + a * (*f - n_)).normalized();
  return n_;
}

}  // namespace walkex::control
