#include "walkex/model/kinematics.hpp"

#include <Eigen/Geometry>

#include "spatial.hpp"
#include "walkex/common/check.hpp"

namespace walkex::model {

using detail::ang;
using detail::lin;

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  WALKEX_CHECK_SIZE(q.size(), model.nq());
  WALKEX_CHECK_SIZE(data.R_world.size(), model.nBodies());  // a Data made for another model
  const auto& bodies = model.bodies();
  const Eigen::Quaterniond quat = model::baseQuaternion(q).normalized();
  data.R_world[0] = quat.toRotationMatrix();
  data.p_world[0] = q.head<3>();
  const Eigen::Vector3d O = data.p_world[0];
  data.S[0].setZero();  // the base's motion is its own six columns, not one vector

  for (int i = 0; i < model.nBodies(); ++i) {
    const Body& b = bodies[i];
    if (i > 0) {
      const Eigen::Matrix3d& Rp = data.R_world[b.parent];
      const Eigen::Matrix3d R_joint = Rp * b.R_parent_joint;
      const Eigen::Vector3d p_joint = data.p_world[b.parent] + Rp * b.p_parent_joint;
      const Eigen::Vector3d axis_w = R_joint * b.axis;
      const double qi = b.scale * q[b.q_index] + b.offset;
      if (b.joint_type == JointType::kRevolute) {
        data.R_world[i].noalias() = R_joint * Eigen::AngleAxisd(qi, b.axis).toRotationMatrix();
        data.p_world[i] = p_joint;
        data.S[i].head<3>() = b.scale * (p_joint - O).cross(axis_w);
        data.S[i].tail<3>() = b.scale * axis_w;
      } else {
        data.R_world[i] = R_joint;
        data.p_world[i] = p_joint + qi * axis_w;
        data.S[i].head<3>() = b.scale * axis_w;
        data.S[i].tail<3>().setZero();
      }
    }
    // Body inertia about O in world axes: parallel-axis theorem on the rotated COM inertia.
    const Eigen::Matrix3d& R = data.R_world[i];
    const Eigen::Vector3d c = R * b.com + (data.p_world[i] - O);
    SpatialInertia& Y = data.Y[i];
    Y.m = b.mass;
    Y.h = b.mass * c;
    Y.I.noalias() = R * b.inertia_com * R.transpose();
    Y.I += b.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }

  const auto& frames = model.frames();
  for (int f = 0; f < model.nFrames(); ++f) {
    const Frame& fr = frames[f];
    data.R_frame[f].noalias() = data.R_world[fr.body] * fr.R_body_frame;
    data.p_frame[f] = data.p_world[fr.body] + data.R_world[fr.body] * fr.p_body_frame;
  }
  data.kinematics_level = 1;
}

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& u) {
  WALKEX_CHECK_SIZE(u.size(), model.nu());
  forwardKinematics(model, data, q);
  const auto& bodies = model.bodies();
  // Base: twist at O of v_I and ω = R ω_B. At a fixed point, the spatial acceleration's linear
  // part is a_B − ω × v_B; with u̇ = 0 that leaves −ω × v_B.
  const Eigen::Vector3d w = data.R_world[0] * u.segment<3>(3);
  data.V[0].head<3>() = u.head<3>();
  data.V[0].tail<3>() = w;
  data.A_bias[0].head<3>() = -w.cross(u.head<3>());
  data.A_bias[0].tail<3>().setZero();
  for (int i = 1; i < model.nBodies(); ++i) {
    const Body& b = bodies[i];
    const Vector6d vj = data.S[i] * u[b.u_index];
    data.V[i] = data.V[b.parent] + vj;
    data.A_bias[i] = data.A_bias[b.parent] + detail::motionCross(data.V[i], vj);
  }
  data.kinematics_level = 2;
}

Vector6d frameVelocity(const Model& model, const Data& data, int frame, ReferenceFrame ref) {
  WALKEX_THROW_UNLESS(data.kinematics_level >= 2, "forwardKinematics(model, data, q, u) first");
  WALKEX_THROW_UNLESS(frame >= 0 && frame < model.nFrames(), "frame " + std::to_string(frame));
  const int b = model.frames()[frame].body;
  const Eigen::Vector3d r = data.p_frame[frame] - data.p_world[0];
  const Vector6d& V = data.V[b];
  Vector6d out;
  out.head<3>() = lin(V) + ang(V).cross(r);
  out.tail<3>() = ang(V);
  if (ref == ReferenceFrame::kLocal) {
    const Eigen::Matrix3d& R = data.R_frame[frame];
    out.head<3>() = R.transpose() * out.head<3>();
    out.tail<3>() = R.transpose() * out.tail<3>();
  }
  return out;
}

}  // namespace walkex::model
