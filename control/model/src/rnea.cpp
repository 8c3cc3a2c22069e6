#include "walkex/model/rnea.hpp"

#include "spatial.hpp"
#include "walkex/model/kinematics.hpp"

#include "walkex/common/check.hpp"

namespace walkex::model {

using detail::ang;
using detail::lin;

namespace {

/// Backward pass shared by h and τ: body forces F_i = Y_i A_i + V_i ×* Y_i V_i with the given
/// accelerations, accumulated towards the base and projected on each joint's motion.
void backwardPass(const Model& model, Data& data, const std::vector<Vector6d>& A,
                  Eigen::VectorXd& out) {
  const auto& bodies = model.bodies();
  const int n = model.nBodies();
  for (int i = 0; i < n; ++i) {
    const Vector6d momentum = detail::applyInertia(data.Y[i], data.V[i]);
    data.F[i] = detail::applyInertia(data.Y[i], A[i]) + detail::forceCross(data.V[i], momentum);
  }
  out.setZero();
  for (int i = n - 1; i > 0; --i) {
    out[bodies[i].u_index] += data.S[i].dot(data.F[i]);
    data.F[bodies[i].parent] += data.F[i];
  }
  out.head<3>() = lin(data.F[0]);
  out.segment<3>(3) = data.R_world[0].transpose() * ang(data.F[0]);
}

}  // namespace

void nonlinearEffects(const Model& model, Data& data) {
  WALKEX_THROW_UNLESS(data.kinematics_level >= 2, "forwardKinematics(model, data, q, u) first");
  // Gravity as a fictitious upward acceleration of everything: A = A_bias − [g; 0].
  const Eigen::Vector3d g = model.gravity();
  for (int i = 0; i < model.nBodies(); ++i) {
    data.A[i] = data.A_bias[i];
    data.A[i].head<3>() -= g;
  }
  backwardPass(model, data, data.A, data.h);
}

void rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
          const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& ud) {
  WALKEX_CHECK_SIZE(ud.size(), model.nu());
  forwardKinematics(model, data, q, u);
  const auto& bodies = model.bodies();
  const Eigen::Matrix3d& R0 = data.R_world[0];
  // Base at the fixed point O: linear a_B − ω × v_B − g; angular d/dt(R ω_B) = R ω̇_B.
  data.A[0].head<3>() = ud.head<3>() + data.A_bias[0].head<3>() - model.gravity();
  data.A[0].tail<3>() = R0 * ud.segment<3>(3);
  for (int i = 1; i < model.nBodies(); ++i) {
    const Body& b = bodies[i];
    data.A[i] = data.A[b.parent] + data.S[i] * ud[b.u_index] +
                detail::motionCross(data.V[i], data.S[i] * u[b.u_index]);
  }
  backwardPass(model, data, data.A, data.tau);
}

}  // namespace walkex::model
