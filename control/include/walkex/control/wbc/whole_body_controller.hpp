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

  WholeBodyController(const model::Model& model, const ControllerConfig& config, double wheel_radius = 0.6296);
  WholeBodyController(const WholeBodyController&) = delete;
  WholeBodyController& operator=(const WholeBodyController&) = delete;

  /// One solve at the measured (q, u) for the reference point `ref` (its stance flags decide
  /// the contacts). `normals`: the terrain normal assumed under each wheel. False when the
  /// physics level failed (then the torques are those of the last successful solve).
  bool update(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const interface::ReferencePoint& ref,
              const std::array<Eigen::Vector3d, interface::kLegs>& normals);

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
  const Task& baseRollPitchHeightTask() const { return base_rph_; }
  const Task& baseYawXyTask() const { return base_yxy_; }
  const Task& rollingTask() const { return rolling_; }
  const Task& eomTask() const { return eom_; }
  const Task& shovelTask() const { return shovel_; }
  const Task& wheelYawTask() const { return wheel_yaw_; }
  const Task& wheelXyTask() const { return wheel_xy_; }

 private:
  void buildTasks(const interface::ReferencePoint& ref);
  void addLevel(int level);

  const model::Model& model_;
  ControllerConfig config_;
  int nu_, nj_, n_;
  /// The solver's force variables are λ̃ = λ / W, W the machine's weight: O(1) like the
  /// accelerations, so that one level's rows and one QP's variables are alike in scale.
  double force_scale_;
  model::Data data_, ref_data_;
  ContactKinematics contacts_;
  int base_frame_, shovel_frame_;
  model::Matrix6Xd J6_;
  std::array<bool, interface::kLegs> stance_{};
  std::vector<int> torque_joints_;

  Task eom_, rolling_, swing_forces_, base_rph_, base_yxy_, wheel_yaw_, wheel_xy_, shovel_, swing_wheels_,
      regularization_;
  Eigen::MatrixXd D_torque_, D_friction_, D_limits_;
  Eigen::VectorXd lo_torque_, hi_torque_, hi_friction_, lo_friction_, lo_limits_, hi_limits_;
  int friction_rows_ = 0;

  double dt_ = 0.0, last_ref_t_ = -1.0;
  Eigen::Vector2d integral_rp_ = Eigen::Vector2d::Zero();
  double integral_z_ = 0.0;

  HierarchicalQp hqp_;
  Eigen::VectorXd udot_, lambda_, tau_;
};

}  // namespace walkex::control
