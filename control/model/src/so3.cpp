#include "walkex/model/so3.hpp"

#include <cmath>

namespace walkex::model {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

Eigen::Quaterniond quatExp(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  const double half = 0.5 * angle;
  // sin(θ/2)/θ by its Taylor series below 1e-4 rad: exact to double precision there.
  const double k = angle < 1e-4 ? 0.5 - angle * angle / 48.0 : std::sin(half) / angle;
  return Eigen::Quaterniond(std::cos(half), k * phi.x(), k * phi.y(), k * phi.z());
}

Eigen::Vector3d quatLog(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // shortest rotation: angle in [0, π]
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  // θ = 2·atan2(s, w); the ratio θ/s by its series for small s.
  const double k = s < 1e-8 ? 2.0 / q.w() * (1.0 - s * s / (3.0 * q.w() * q.w()))
                            : 2.0 * std::atan2(s, q.w()) / s;
  return k * v;
}

Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) { return quatLog(Eigen::Quaterniond(R)); }

Eigen::Quaterniond boxPlus(const Eigen::Quaterniond& q, const Eigen::Vector3d& delta) {
  return (q * quatExp(delta)).normalized();
}

Eigen::Vector3d boxMinus(const Eigen::Quaterniond& q1, const Eigen::Quaterniond& q0) {
  return quatLog(q0.conjugate() * q1);
}

}  // namespace walkex::model
