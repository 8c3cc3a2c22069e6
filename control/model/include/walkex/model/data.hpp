// Data: the workspace every model algorithm writes into. Sized once for a Model; afterwards no
// algorithm allocates. One Data per thread.
//
// Spatial quantities are 6-vectors [linear; angular], expressed in world-aligned axes with the
// reference point O at the base origin at the current instant (a fixed point that coincides
// with the base origin now). Keeping O at the base keeps the lever arms small wherever the
// machine is, and makes composite inertias plain sums.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "walkex/model/model.hpp"
#include "walkex/model/types.hpp"

namespace walkex::model {

/// Rigid-body inertia about O, world-aligned: mass, first moment h = m·c (c from O), rotational
/// inertia about O.
struct SpatialInertia {
  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
};

class Data {
 public:
  explicit Data(const Model& model);

  // --- forwardKinematics(q) ---
  std::vector<Eigen::Matrix3d> R_world;  ///< per body: orientation in I
  std::vector<Eigen::Vector3d> p_world;  ///< per body: origin in I
  std::vector<Eigen::Matrix3d> R_frame;  ///< per frame: orientation in I
  std::vector<Eigen::Vector3d> p_frame;  ///< per frame: origin in I
  std::vector<Vector6d> S;               ///< per body: its joint's motion (mimic factor applied)
  std::vector<SpatialInertia> Y;         ///< per body: its inertia about O
  // --- forwardKinematics(q, u) ---
  std::vector<Vector6d> V;       ///< per body: twist
  std::vector<Vector6d> A_bias;  ///< per body: spatial acceleration for u̇ = 0, no gravity
  // --- algorithm outputs ---
  std::vector<SpatialInertia> Yc;  ///< per body: composite inertia of its subtree
  std::vector<Vector6d> F;         ///< per body: spatial force (RNEA backward pass)
  std::vector<Vector6d> A;         ///< per body: spatial acceleration (full RNEA)
  Eigen::MatrixXd M;               ///< massMatrix: n_u × n_u
  Eigen::VectorXd h;               ///< nonlinearEffects: Coriolis, centrifugal, gravity
  Eigen::VectorXd tau;             ///< rnea
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< centerOfMass: in I
  Matrix3Xd J_com;                                ///< centerOfMassJacobian: 3 × n_u

  /// What the last forwardKinematics call computed: 0 nothing, 1 positions, 2 velocities too.
  int kinematics_level = 0;
};

}  // namespace walkex::model
