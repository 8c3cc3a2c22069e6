#include "walkex/model/configuration.hpp"

#include <cmath>
#include <numbers>

#include "walkex/model/so3.hpp"

namespace walkex::model {

void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& u, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out) {
  const int nj = model.nJoints();
  q_out.head<3>() = q.head<3>() + dt * u.head<3>();
  const Eigen::Quaterniond quat = model::baseQuaternion(q);
  const Eigen::Quaterniond next = boxPlus(quat, dt * u.segment<3>(3));
  q_out.segment<4>(3) = next.coeffs();  // Eigen stores x y z w
  q_out.tail(nj) = q.tail(nj) + dt * u.tail(nj);
}

void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> du) {
  const int nj = model.nJoints();
  du.head<3>() = q1.head<3>() - q0.head<3>();
  const Eigen::Quaterniond a = model::baseQuaternion(q0);
  const Eigen::Quaterniond b = model::baseQuaternion(q1);
  du.segment<3>(3) = boxMinus(b, a);
  du.tail(nj) = q1.tail(nj) - q0.tail(nj);
}

Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.nq());
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int i = 0; i < 3; ++i) q[i] = box(rng);
  Eigen::Vector4d quat;
  for (int i = 0; i < 4; ++i) quat[i] = gauss(rng);
  q.segment<4>(3) = quat.normalized();
  for (const Joint& j : model.joints()) {
    const double lo = j.continuous ? -std::numbers::pi : j.limits.lower;
    const double hi = j.continuous ? std::numbers::pi : j.limits.upper;
    q[j.q_index] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

}  // namespace walkex::model
