#include "walkex/model/jacobians.hpp"

#include "spatial.hpp"
#include "walkex/model/so3.hpp"

#include "walkex/common/check.hpp"

namespace walkex::model {

using detail::ang;
using detail::lin;

void frameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame ref,
                   Eigen::Ref<Matrix6Xd> J) {
  WALKEX_THROW_UNLESS(data.kinematics_level >= 1, "forwardKinematics first");
  WALKEX_THROW_UNLESS(frame >= 0 && frame < model.nFrames(), "frame " + std::to_string(frame));
  WALKEX_CHECK_SIZE(J.cols(), model.nu());
  const int b = model.frames()[frame].body;
  const Eigen::Vector3d r = data.p_frame[frame] - data.p_world[0];
  const Eigen::Matrix3d& R0 = data.R_world[0];
  J.setZero();
  // Base: v_I moves every point alike; ω_B turns it about the base origin: v = (R ω_B) × r.
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3).noalias() = -skew(r) * R0;
  J.block<3, 3>(3, 3) = R0;
  // Joints on the path; a mimic body adds into its master's column.
  for (int j : model.bodies()[b].support) {
    const Vector6d& S = data.S[j];
    const int k = model.bodies()[j].u_index;
    J.col(k).head<3>() += lin(S) + ang(S).cross(r);
    J.col(k).tail<3>() += ang(S);
  }
  if (ref == ReferenceFrame::kLocal) {
    const Eigen::Matrix3d Rt = data.R_frame[frame].transpose();
    for (int c = 0; c < J.cols(); ++c) {
      const Eigen::Vector3d v = Rt * J.col(c).head<3>();
      const Eigen::Vector3d w = Rt * J.col(c).tail<3>();
      J.col(c).head<3>() = v;
      J.col(c).tail<3>() = w;
    }
  }
}

Vector6d frameBiasAcceleration(const Model& model, const Data& data, int frame,
                               ReferenceFrame ref) {
  WALKEX_THROW_UNLESS(data.kinematics_level >= 2, "forwardKinematics(model, data, q, u) first");
  WALKEX_THROW_UNLESS(frame >= 0 && frame < model.nFrames(), "frame " + std::to_string(frame));
  const int b = model.frames()[frame].body;
  const Eigen::Vector3d r = data.p_frame[frame] - data.p_world[0];
  const Vector6d& V = data.V[b];
  const Vector6d& A = data.A_bias[b];
  // Spatial acceleration moved to the frame's origin; the classical one adds ω × v there.
  const Eigen::Vector3d a_spatial = lin(A) + ang(A).cross(r);
  Vector6d out;
  out.tail<3>() = ang(A);
  if (ref == ReferenceFrame::kWorldAligned) {
    const Eigen::Vector3d v_p = lin(V) + ang(V).cross(r);
    out.head<3>() = a_spatial + ang(V).cross(v_p);
  } else {
    const Eigen::Matrix3d Rt = data.R_frame[frame].transpose();
    out.head<3>() = Rt * a_spatial;
    out.tail<3>() = Rt * out.tail<3>();
  }
  return out;
}

}  // namespace walkex::model
