// The whole-body controller (the paper's Section III, Table I): one hierarchical QP over
// x = [u̇; λ] (λ: 3-D forces at the four wheels' contact points, forced to zero off stance),
//   level "physics"  floating-base EoM (6 rows), rolling constraint of stance wheels (no lateral
//                    velocity change beyond turning, no normal acceleration), swing forces = 0;
//                    inequalities: joint torque limits through the EoM, joint position and
//                    velocity limits as accelerations, inner friction pyramid + minimum normal
//                    force in the terrain-normal frame;
//   then base roll/pitch/height, base yaw/x/y with stance-wheel yaw (eq. 12–14, with the
//   pure-pursuit term) and x/y, the swing limbs (the shovel; a lifted wheel's hub), and the
//   regularisation of u̇ and λ, at the levels controller.yaml assigns.
// Torques follow from the joint rows of the EoM: τ = M_j u̇ + h_j − J_cjᵀ λ. The solver's force
// variables are scaled by the machine's weight (and the EoM rows by its mass): see force_scale_.
//
// update() allocates nothing; time per level is kept (HqpLevelResult::time_us).
#pragma once

#include <array>
#include <memory>

#include <Eigen/Core>

#include "walkex/control/controller_config.hpp"
#include "walkex/control/hqp/hierarchical_qp.hpp"
#include "walkex/control/wbc/contact_kinematics.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"

namespace walkex::control {

class WholeBodyController {
 public:
  static constexpr int kForces = 3 * interface::kLegs;

  /// The wheels roll on the model's radius (its URDF's wheel cylinders).
  WholeBodyController(const model::Model& model, const ControllerConfig& config);
  WholeBodyController(const WholeBodyController&) = delete;
  WholeBodyController& operator=(const WholeBodyController&) = delete;

  /// One solve at the measured (q, u) for the reference point `ref` (its stance flags decide
  /// the contacts). `normals`: the terrain normal assumed under each wheel. False when the
  /// physics level failed (then the torques are those of the last successful solve).
  bool update(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
              const interface::ReferencePoint& ref,
              const std::array<Eigen::Vector3d, interface::kLegs>& normals);

  /// The ground's normal the friction pyramids stand on (unit; +z by default): the pyramid
  /// |t·λ| ≤ μ/√2 n·λ about it, n·λ ≥ f_min. On a slope the holding force leans uphill in the
  /// wheel's kinematic frame, and a pyramid about +z would allow what the slope's soil cannot.
  void setFrictionConeNormal(const Eigen::Vector3d& n) { cone_normal_ = n.normalized(); }
  const Eigen::Vector3d& frictionConeNormal() const { return cone_normal_; }

  const Eigen::VectorXd& acceleration() const { return udot_; }  ///< u̇, n_u
  /// Contact force on wheel `leg` (from the ground), in I.
  Eigen::Vector3d contactForce(int leg) const { return lambda_.segment<3>(3 * leg); }
  const Eigen::VectorXd& jointTorques() const { return tau_; }  ///< per joint (all joints)
  const HierarchicalQp& solver() const { return hqp_; }
  const ContactKinematics& contacts() const { return contacts_; }
  const model::Data& data() const { return data_; }
  const model::Data& referenceData() const { return ref_data_; }

  // Task rows as last built (for tests: each task's matrix and right-hand side).
  struct Task {
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    int rows = 0;
  };
  const Task& baseRollPitchHeightTask() const { return tasks_[kBaseRollPitchHeight]; }
  const Task& baseYawXyTask() const { return tasks_[kBaseYawXy]; }
  const Task& rollingTask() const { return tasks_[kRolling]; }
  const Task& eomTask() const { return tasks_[kEom]; }
  const Task& shovelTask() const { return tasks_[kShovel]; }
  const Task& wheelYawTask() const { return tasks_[kWheelYaw]; }
  const Task& wheelXyTask() const { return tasks_[kWheelXy]; }
  /// lower ≤ D x ≤ upper.
  struct Bounds {
    Eigen::MatrixXd D;
    Eigen::VectorXd lower, upper;
    int rows = 0;
  };
  const Bounds& frictionBounds() const { return bounds_[kFriction]; }

  /// The solver's capacity, summed over the task lists below: equality and inequality rows.
  static int equalityCapacity(const model::Model& model);
  static int inequalityCapacity(const model::Model& model);

 private:
  // Table I's tasks, one formulate…() each; kEqualityTasks lists them with their level and their
  // most rows, in the order a level adds them. Adding a task: its enum entry, its row in
  // kEqualityTasks, its formulate function.
  enum EqualityTaskId {
    kEom,
    kRolling,
    kSwingForces,
    kBaseRollPitchHeight,
    kBaseYawXy,
    kWheelYaw,
    kWheelXy,
    kShovel,
    kSwingWheels,
    kRegularization,
    kEqualityTaskCount
  };
  enum InequalityTaskId { kTorqueLimits, kFriction, kJointLimits, kInequalityTaskCount };
  using Formulate = void (WholeBodyController::*)(const interface::ReferencePoint&, Task&);
  using FormulateBounds = void (WholeBodyController::*)(const interface::ReferencePoint&, Bounds&);
  struct EqualitySpec {
    int ControllerConfig::Priorities::*level;
    int (*max_rows)(const model::Model&);
    Formulate formulate;
  };
  struct InequalitySpec {
    int ControllerConfig::Priorities::*level;
    int (*max_rows)(const model::Model&);
    FormulateBounds formulate;
  };
  static const std::array<EqualitySpec, kEqualityTaskCount> kEqualityTasks;
  static const std::array<InequalitySpec, kInequalityTaskCount> kInequalityTasks;

  // physics
  void formulateEomTask(const interface::ReferencePoint& ref, Task& t);
  void formulateRollingTask(const interface::ReferencePoint& ref, Task& t);
  void formulateSwingForcesTask(const interface::ReferencePoint& ref, Task& t);
  void formulateTorqueLimits(const interface::ReferencePoint& ref, Bounds& t);
  void formulateFrictionCone(const interface::ReferencePoint& ref, Bounds& t);
  void formulateJointLimits(const interface::ReferencePoint& ref, Bounds& t);
  // the base, the wheels, the swing limbs, the regularisation
  void formulateBaseRollPitchHeightTask(const interface::ReferencePoint& ref, Task& t);
  void formulateBaseYawXyTask(const interface::ReferencePoint& ref, Task& t);
  void formulateWheelYawTask(const interface::ReferencePoint& ref, Task& t);
  void formulateWheelXyTask(const interface::ReferencePoint& ref, Task& t);
  void formulateShovelTask(const interface::ReferencePoint& ref, Task& t);
  void formulateSwingWheelsTask(const interface::ReferencePoint& ref, Task& t);
  void formulateRegularizationTask(const interface::ReferencePoint& ref, Task& t);
  /// The base's errors against the reference, shared by its two tasks (and the integrals).
  void updateBaseErrors();
  void addLevel(int level);

  const model::Model& model_;
  ControllerConfig config_;
  Eigen::Vector3d cone_normal_ = Eigen::Vector3d::UnitZ();
  int nu_, nj_, n_;
  /// The solver's force variables are λ̃ = λ / W, W the machine's weight: O(1) like the
  /// accelerations, so that one level's rows and one QP's variables are alike in scale.
  double force_scale_;
  model::Data data_, ref_data_;
  ContactKinematics contacts_;
  /// The same wheels with their contact points along the pyramids' normal (the ground's, not
  /// +z): where the ground's forces act. On a slope that point lies r·sin θ up or down it from
  /// below the hub (15 cm on 15°); the EoM's force columns and the torques use it. The tasks keep
  /// contacts_, whose points the reference's wheel positions are measured like.
  ContactKinematics load_contacts_;
  int base_frame_, shovel_frame_;
  model::Matrix6Xd J6_;
  std::array<bool, interface::kLegs> stance_{};
  const Eigen::VectorXd* q_ = nullptr;  // the state update() was called with
  const Eigen::VectorXd* u_ = nullptr;
  std::vector<int> torque_joints_;

  std::array<Task, kEqualityTaskCount> tasks_;
  std::array<Bounds, kInequalityTaskCount> bounds_;
  struct BaseErrors {
    model::Matrix6Xd J;
    model::Vector6d bias, twist, twist_ref;
    Eigen::Vector3d e_rot, e_pos;
  } base_;

  double dt_ = 0.0, last_ref_t_ = -1.0;
  Eigen::Vector2d integral_rp_ = Eigen::Vector2d::Zero();
  double integral_z_ = 0.0;

  HierarchicalQp hqp_;
  Eigen::VectorXd udot_, lambda_, tau_;
};

}  // namespace walkex::control
