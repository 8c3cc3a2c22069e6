// The velocity-level IK for the limbs that take no torque (TURN, EE_ROLL, EE_YAW) and for swing
// limbs (issue [wbc], Section III-D): a hierarchical least-squares over u with the same solver,
//   1. the base twist as estimated; the stance wheels' rolling constraint at velocity level
//      (no lateral, no normal contact-point velocity); joint velocity limits;
//   2. the shovel's twist: planned twist + gain · pose error;
//   3. a lifted wheel's hub: planned velocity + gain · position error; and its leg's STEER towards
//      its plan, a radian weighed as `ik.swing_steer_lever_m` of hub position (the hub sits off
//      the steering axis: alone, the hub's rows turn STEER to make up for a lagging HAA);
//   4. every joint: planned velocity + gain · position error (what is left free).
// Its joint velocities command the velocity joints; a swing leg's torque joints are damped
// towards them. update() allocates nothing.
#pragma once

#include <array>

#include <Eigen/Core>

#include "walkex/control/controller_config.hpp"
#include "walkex/control/hqp/hierarchical_qp.hpp"
#include "walkex/control/wbc/contact_kinematics.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"

namespace walkex::control {

class IkController {
 public:
  IkController(const model::Model& model, const ControllerConfig& config);
  IkController(const IkController&) = delete;
  IkController& operator=(const IkController&) = delete;

  /// `data` holds forwardKinematics(q, u) and `contacts` its contact kinematics.
  bool update(const model::Data& data, const ContactKinematics& contacts, const Eigen::VectorXd& q,
              const Eigen::VectorXd& u, const interface::ReferencePoint& ref);
  /// Joint velocities (per joint) of the last solve.
  const Eigen::VectorXd& jointVelocities() const { return qdot_; }
  const HierarchicalQp& solver() const { return hqp_; }

 private:
  const model::Model& model_;
  double gain_;
  double steer_lever_;
  std::array<int, interface::kLegs> steer_{};
  int nu_, nj_, shovel_;
  model::Matrix6Xd J6_;
  Eigen::MatrixXd A1_, A2_, A3_, A4_, D_;
  Eigen::VectorXd b1_, b2_, b3_, b4_, lo_, hi_;
  HierarchicalQp hqp_;
  Eigen::VectorXd qdot_;
};

}  // namespace walkex::control
