#include "walkex/model/crba.hpp"

#include <Eigen/Cholesky>

#include "spatial.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/so3.hpp"

#include "walkex/common/check.hpp"

namespace walkex::model {

using detail::ang;
using detail::lin;

void massMatrix(const Model& model, Data& data) {
  WALKEX_THROW_UNLESS(data.kinematics_level >= 1, "forwardKinematics first");
  detail::compositeInertias(model, data);
  const auto& bodies = model.bodies();
  const Eigen::Matrix3d& R0 = data.R_world[0];
  Eigen::MatrixXd& M = data.M;
  M.setZero();
  // M_ij = S_iᵀ Yc_max(i,j) S_j for i, j on one path. With mimics several bodies share a
  // coordinate: each ordered pair of them contributes, so an off-diagonal pair on the same
  // coordinate adds twice to the diagonal entry.
  for (int i = model.nBodies() - 1; i > 0; --i) {
    const Vector6d F = detail::applyInertia(data.Yc[i], data.S[i]);
    const int ki = bodies[i].u_index;
    for (int j : bodies[i].support) {
      const int kj = bodies[j].u_index;
      const double value = data.S[j].dot(F);
      if (j == i) {
        M(ki, ki) += value;
      } else {
        M(ki, kj) += value;
        M(kj, ki) += value;
      }
    }
    // Base columns: v_I sees the force, ω_B the moment rotated into B.
    const Eigen::Vector3d f = lin(F);
    const Eigen::Vector3d n = R0.transpose() * ang(F);
    M.block<3, 1>(0, ki) += f;
    M.block<3, 1>(3, ki) += n;
    M.block<1, 3>(ki, 0) += f.transpose();
    M.block<1, 3>(ki, 3) += n.transpose();
  }
  const SpatialInertia& Y0 = data.Yc[0];
  const Eigen::Matrix3d hx_R = skew(Y0.h) * R0;
  M.block<3, 3>(0, 0) = Y0.m * Eigen::Matrix3d::Identity();
  M.block<3, 3>(0, 3) = -hx_R;
  M.block<3, 3>(3, 0) = -hx_R.transpose();
  M.block<3, 3>(3, 3).noalias() = R0.transpose() * Y0.I * R0;
}

Eigen::VectorXd lightestJointInertias(const Model& model) {
  Data data(model);
  forwardKinematics(model, data, model.nominalConfiguration());
  massMatrix(model, data);
  const Eigen::MatrixXd m_inverse =
      data.M.llt().solve(Eigen::MatrixXd::Identity(model.nu(), model.nu()));
  Eigen::VectorXd inertia(model.nJoints());
  for (const Joint& j : model.joints()) inertia[j.index] = 1.0 / m_inverse(j.u_index, j.u_index);
  return inertia;
}

}  // namespace walkex::model
