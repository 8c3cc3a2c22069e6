#include "walkex/control/ik/ik_controller.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "walkex/model/jacobians.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::control {

IkController::IkController(const model::Model& model, const ControllerConfig& config)
    : model_(model),
      gain_(config.ik.gain),
      steer_lever_(config.ik.swing_steer_lever_m),
      nu_(model.nu()),
      nj_(model.nJoints()),
      shovel_(model.frameId("SHOVEL")),
      J6_(6, model.nu()),
      A1_(Eigen::MatrixXd::Zero(6 + 2 * interface::kLegs, model.nu())),
      A2_(Eigen::MatrixXd::Zero(6, model.nu())),
      A3_(Eigen::MatrixXd::Zero(4 * interface::kLegs, model.nu())),
      A4_(Eigen::MatrixXd::Zero(model.nJoints(), model.nu())),
      D_(Eigen::MatrixXd::Zero(model.nJoints(), model.nu())),
      b1_(Eigen::VectorXd::Zero(6 + 2 * interface::kLegs)),
      b2_(Eigen::VectorXd::Zero(6)),
      b3_(Eigen::VectorXd::Zero(4 * interface::kLegs)),
      b4_(Eigen::VectorXd::Zero(model.nJoints())),
      lo_(Eigen::VectorXd::Zero(model.nJoints())),
      hi_(Eigen::VectorXd::Zero(model.nJoints())),
      hqp_(model.nu(), 4, 6 + 2 * interface::kLegs + 6 + 4 * interface::kLegs + model.nJoints(),
           model.nJoints()),
      qdot_(Eigen::VectorXd::Zero(model.nJoints())) {
  A1_.topLeftCorner(6, 6).setIdentity();
  A4_.rightCols(nj_).setIdentity();
  D_.rightCols(nj_).setIdentity();
  for (int l = 0; l < interface::kLegs; ++l)
    steer_[l] = model.jointId(std::string(interface::kLegNames[l]) + "_STEER");
  for (const model::Joint& j : model.joints()) {
    lo_[j.index] = -j.limits.velocity;
    hi_[j.index] = j.limits.velocity;
  }
}

bool IkController::update(const model::Data& data, const ContactKinematics& contacts,
                          const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                          const interface::ReferencePoint& ref) {
  // 1. The base moves as estimated; stance wheels neither slide sideways nor sink.
  b1_.head<6>() = u.head<6>();
  int r1 = 6, r3 = 0;
  for (int l = 0; l < interface::kLegs; ++l) {
    const WheelContactKinematics& w = contacts.wheel(l);
    if (ref.stance[l]) {
      A1_.row(r1).noalias() = w.e_y.transpose() * w.J;
      b1_[r1++] = 0.0;
      A1_.row(r1).noalias() = w.normal.transpose() * w.J;
      b1_[r1++] = 0.0;
    } else {
      // 3. A lifted wheel's hub follows the reference hub (the contact point lifted by r).
      const int f = contacts.frame(l);
      const Eigen::Vector3d hub_ref = ref.wheel_position[l] + contacts.radius() * w.normal;
      A3_.middleRows(r3, 3) = w.J_frame.topRows<3>();
      b3_.segment<3>(r3) = ref.wheel_velocity[l] + gain_ * (hub_ref - data.p_frame[f]);
      r3 += 3;
      if (steer_lever_ > 0.0) {
        const model::Joint& sj = model_.joint(steer_[l]);
        const int su = sj.u_index;
        A3_.row(r3).setZero();
        A3_(r3, su) = steer_lever_;
        b3_[r3++] = steer_lever_ * (ref.u[su] + gain_ * (ref.q[sj.q_index] - q[sj.q_index]));
      }
    }
  }
  // 2. The shovel: planned twist plus the pose error.
  model::frameJacobian(model_, data, shovel_, model::ReferenceFrame::kWorldAligned, J6_);
  A2_ = J6_;
  b2_.head<3>() =
      ref.shovel_twist.head<3>() + gain_ * (ref.shovel_position - data.p_frame[shovel_]);
  b2_.tail<3>() = ref.shovel_twist.tail<3>() +
                  gain_ * model::rotationLog(ref.shovel_orientation.toRotationMatrix() *
                                             data.R_frame[shovel_].transpose());
  // 4. Every joint towards its planned motion.
  for (const model::Joint& j : model_.joints()) {
    const double e = ref.q[j.q_index] - q[j.q_index];
    b4_[j.index] =
        ref.u[j.u_index] + gain_ * (j.continuous ? std::atan2(std::sin(e), std::cos(e)) : e);
  }
  hqp_.reset();
  hqp_.beginLevel();
  hqp_.addEquality(A1_.topRows(r1), b1_.head(r1));
  hqp_.addInequality(D_, lo_, hi_);
  hqp_.beginLevel();
  hqp_.addEquality(A2_, b2_);
  hqp_.beginLevel();
  if (r3 > 0) hqp_.addEquality(A3_.topRows(r3), b3_.head(r3));
  hqp_.beginLevel();
  hqp_.addEquality(A4_, b4_);
  hqp_.solve();
  if (!hasSolution(hqp_.level(0).status)) return false;
  qdot_ = hqp_.x().tail(nj_);
  return true;
}

}  // namespace walkex::control
