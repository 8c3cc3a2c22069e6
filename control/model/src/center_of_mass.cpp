#include "walkex/model/center_of_mass.hpp"

#include "spatial.hpp"
#include "walkex/model/so3.hpp"

#include "walkex/common/check.hpp"

namespace walkex::model {

using detail::ang;
using detail::lin;

void centerOfMass(const Model& model, Data& data) {
  WALKEX_THROW_UNLESS(data.kinematics_level >= 1, "forwardKinematics first");
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.nBodies(); ++i) first += data.Y[i].h;
  data.com = data.p_world[0] + first / model.totalMass();
}

void centerOfMassJacobian(const Model& model, Data& data) {
  WALKEX_THROW_UNLESS(data.kinematics_level >= 1, "forwardKinematics first");
  detail::compositeInertias(model, data);
  const double m = model.totalMass();
  const Eigen::Vector3d c = data.Yc[0].h / m;  // from O
  data.com = data.p_world[0] + c;
  Matrix3Xd& J = data.J_com;
  J.setZero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3).noalias() = -skew(c) * data.R_world[0];
  // A joint moves its subtree: Σ m_k (S_lin + S_ang × c_k) = m_sub S_lin + S_ang × h_sub.
  for (int i = 1; i < model.nBodies(); ++i) {
    const Vector6d& S = data.S[i];
    J.col(model.bodies()[i].u_index) += (data.Yc[i].m * lin(S) + ang(S).cross(data.Yc[i].h)) / m;
  }
}

}  // namespace walkex::model
