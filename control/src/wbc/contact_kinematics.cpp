#include "walkex/control/wbc/contact_kinematics.hpp"

#include <cmath>

#include "walkex/model/jacobians.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::control {

ContactKinematics::ContactKinematics(const model::Model& model, double wheel_radius)
    : model_(model), radius_(wheel_radius) {
  for (int l = 0; l < interface::kLegs; ++l) {
    frames_[l] = model.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER");
    wheels_[l].J.resize(3, model.nu());
    wheels_[l].J_frame.resize(6, model.nu());
  }
}

void ContactKinematics::update(const model::Data& data,
                               const std::array<Eigen::Vector3d, interface::kLegs>& normals) {
  for (int l = 0; l < interface::kLegs; ++l) {
    WheelContactKinematics& w = wheels_[l];
    const int f = frames_[l];
    model::frameJacobian(model_, data, f, model::ReferenceFrame::kWorldAligned, w.J_frame);
    w.frame_bias =
        model::frameBiasAcceleration(model_, data, f, model::ReferenceFrame::kWorldAligned);
    const model::Vector6d twist =
        model::frameVelocity(model_, data, f, model::ReferenceFrame::kWorldAligned);
    w.frame_velocity = twist.head<3>();
    w.omega = twist.tail<3>();
    place(l, data, normals[l]);
  }
}

void ContactKinematics::update(const ContactKinematics& same_frames, const model::Data& data,
                               const std::array<Eigen::Vector3d, interface::kLegs>& normals) {
  for (int l = 0; l < interface::kLegs; ++l) {
    WheelContactKinematics& w = wheels_[l];
    const WheelContactKinematics& o = same_frames.wheels_[l];
    w.J_frame = o.J_frame;
    w.frame_bias = o.frame_bias;
    w.frame_velocity = o.frame_velocity;
    w.omega = o.omega;
    place(l, data, normals[l]);
  }
}

void ContactKinematics::place(int l, const model::Data& data, const Eigen::Vector3d& normal) {
  WheelContactKinematics& w = wheels_[l];
  const int f = frames_[l];
  const Eigen::Matrix3d& R = data.R_frame[f];
  w.normal = normal;
  // Rolling frame: the axle's projection on the ground plane and the rolling direction ⟂ both.
  const Eigen::Vector3d axle = R.col(1);
  w.e_y = (axle - axle.dot(w.normal) * w.normal).normalized();
  w.e_x = w.e_y.cross(w.normal);
  w.yaw = std::atan2(w.e_x.y(), w.e_x.x());
  // The lowest rim point: from the centre along −n projected into the wheel plane.
  Eigen::Vector3d down = -(w.normal - w.normal.dot(axle) * axle);
  down.normalize();
  const Eigen::Vector3d d = radius_ * down;
  w.point = data.p_frame[f] + d;
  // v_p = v_W + ω × d  →  J_p = J_v − [d]× J_ω;  a_p = a_W + α × d + ω × (ω × d).
  w.J.noalias() = w.J_frame.topRows<3>() - model::skew(d) * w.J_frame.bottomRows<3>();
  w.velocity = w.frame_velocity + w.omega.cross(d);
  w.bias =
      w.frame_bias.head<3>() + w.frame_bias.tail<3>().cross(d) + w.omega.cross(w.omega.cross(d));
}

}  // namespace walkex::control
