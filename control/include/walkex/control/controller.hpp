// The control stack's entry point: Controller::tick(measurement, state, reference, t) → Command.
//
//   WbcController      whole-body control (HQP over u̇, λ) → torques for the torque joints, plus
//                      impedance PD on the stance legs; the velocity-level IK (ik/) for the
//                      velocity joints (TURN, EE_ROLL, EE_YAW) and swing legs; encoder-free wheel
//                      speed control; the mixer.
//   JointPdController  the baseline without whole-body control: PID on every torque joint
//                      around the reference's joint trajectory, the same IK and wheel loop.
//
// Both take the base state from an EstimatedState and the joints from the encoders. The wheels
// have no encoders: their angle never matters to the kinematics used here (the wheel frames do
// not spin), and their speed is taken as the last command — nothing reads a wheel speed.
// tick() allocates nothing; its timing is kept per tick.
#pragma once

#include <array>
#include <limits>
#include <memory>

#include <Eigen/Core>

#include "walkex/control/controller_config.hpp"
#include "walkex/control/ground_normal.hpp"
#include "walkex/control/ik/ik_controller.hpp"
#include "walkex/control/mixer.hpp"
#include "walkex/control/steering_compensation.hpp"
#include "walkex/control/wbc/whole_body_controller.hpp"
#include "walkex/control/wheel_speed_controller.hpp"
#include "walkex/interface/estimated_state.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/interface/robot_interface.hpp"
#include "walkex/model/model.hpp"

namespace walkex::control {

struct TickTiming {
  double total_us = 0.0;
  double wbc_us = 0.0;  ///< of which the HQP (per level: WholeBodyController::solver().level(k))
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual void tick(const interface::Measurement& m, const interface::EstimatedState& state,
                    const interface::ReferencePoint& ref, double t, interface::Command& out) = 0;
  virtual const char* name() const = 0;
  const TickTiming& timing() const { return timing_; }
  /// The configuration the last tick used (base from the estimate, joints from the encoders).
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& u() const { return u_; }
  const WheelSpeedController& wheelSpeed() const { return wheel_; }
  /// Each wheel's hub velocity (I, m/s) at the last tick: the frame-W-fixed contact point's, from
  /// the estimated base and the leg encoders (what the reference clock's stall guard reads).
  const std::array<Eigen::Vector3d, interface::kLegs>& hubVelocities() const {
    return hub_velocity_;
  }

 protected:
  Controller(const model::Model& model, const ControllerConfig& config);
  void assembleState(const interface::Measurement& m, const interface::EstimatedState& state,
                     const interface::ReferencePoint& ref);
  /// `ref` with each stance leg's STEER turned by its lateral-slip compensation (the last tick's:
  /// SteeringCompensation), what both controllers track; `ref` itself when that is off.
  const interface::ReferencePoint& compensated(const interface::ReferencePoint& ref);
  /// IK velocities for the velocity joints (a swing leg's torque joints damped towards them with
  /// `swing_damping`), wheel speeds from the contact points; then the mixer. `data` holds
  /// forwardKinematics(q_, u_).
  void finish(const interface::ReferencePoint& ref, const model::Data& data,
              const ContactKinematics& contacts, const Eigen::VectorXd& swing_damping, double dt,
              interface::Command& out);

  const model::Model& model_;
  ControllerConfig config_;
  Mixer mixer_;
  WheelSpeedController wheel_;
  SteeringCompensation steering_;
  /// The terrain normal of the contact kinematics: +z under every wheel (the friction pyramids
  /// stand on WbcController's GroundNormal).
  std::array<Eigen::Vector3d, interface::kLegs> normals_;
  std::array<int, interface::kLegs> wheel_centre_frame_{};
  std::array<int, interface::kLegs> steer_q_{};               // q index of each leg's STEER
  std::array<double, interface::kLegs> steer_per_heading_{};  // rad of STEER per rad of heading
  interface::ReferencePoint compensated_;
  IkController ik_;
  std::vector<int> leg_of_;  // per joint: its leg, or −1
  Eigen::VectorXd q_, u_, torques_, velocities_;
  std::array<double, interface::kLegs> wheel_speed_{};
  std::array<Eigen::Vector3d, interface::kLegs> hub_velocity_{
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
      Eigen::Vector3d::Zero()};
  Eigen::Vector2d ground_slip_ = Eigen::Vector2d::Constant(
      std::numeric_limits<double>::quiet_NaN());  ///< the estimate's, this tick
  double last_t_ = -1.0;
  TickTiming timing_;
};

class WbcController final : public Controller {
 public:
  WbcController(const model::Model& model, const ControllerConfig& config);
  void tick(const interface::Measurement& m, const interface::EstimatedState& state,
            const interface::ReferencePoint& ref, double t, interface::Command& out) override;
  const char* name() const override { return "wbc"; }
  const WholeBodyController& wbc() const { return wbc_; }

 private:
  WholeBodyController wbc_;
  GroundNormal ground_;                  ///< what the friction pyramids stand on
  Eigen::VectorXd stiffness_, damping_;  // impedance per joint
  Eigen::VectorXd viscous_;              // viscous friction fed forward, per joint
};

class JointPdController final : public Controller {
 public:
  JointPdController(const model::Model& model, const ControllerConfig& config);
  void tick(const interface::Measurement& m, const interface::EstimatedState& state,
            const interface::ReferencePoint& ref, double t, interface::Command& out) override;
  const char* name() const override { return "joint-pd"; }

 private:
  model::Data data_;
  ContactKinematics contacts_;
  Eigen::VectorXd kp_, kd_, ki_, integral_, no_damping_;
};

/// "wbc" or "joint-pd"; throws std::invalid_argument otherwise.
std::unique_ptr<Controller> makeController(const std::string& name, const model::Model& model,
                                           const ControllerConfig& config);

}  // namespace walkex::control
