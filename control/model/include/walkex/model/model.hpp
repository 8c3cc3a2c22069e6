// The machine's rigid-body model: an immutable kinematic tree with a floating base, built once
// from the URDF and machine.yaml (see load.hpp) and shared by every algorithm.
//
// Coordinates (ARCHITECTURE.md): q = [r_IB (I); q_IB (x y z w); q_j], u = [v_B (I); ω_IB (B); q̇_j].
// A URDF mimic joint is not a coordinate: its body moves by `scale · q[master] + offset`, so
// every algorithm sees it through its master's column. Fixed joints are merged: the child's
// inertia joins its parent body and the child link becomes a Frame.
//
// Copyable value; algorithms never modify it. Their scratch space is walkex::model::Data.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "walkex/model/machine_config.hpp"

namespace walkex::model {

/// The legs, in this order everywhere: left front, right front, left hind, right hind. A leg is
/// the chain from the base to the body of its frame `<leg>_WHEEL_CENTER`.
inline constexpr int kLegs = 4;
inline constexpr std::array<const char*, kLegs> kLegNames = {"LF", "RF", "LH", "RH"};

enum class JointType { kFloating, kRevolute, kPrismatic };

/// One rigid body of the tree: a URDF link with the fixed links below it merged in.
struct Body {
  std::string name;        ///< URDF link name
  std::string joint_name;  ///< URDF joint that moves it ("" for the base)
  int parent = -1;         ///< body index; -1 for the base (body 0)
  JointType joint_type = JointType::kFloating;
  int joint = -1;      ///< index in Model::joints() of the coordinate that moves it
  int q_index = -1;    ///< index of that coordinate in q
  int u_index = -1;    ///< index of that coordinate in u
  double scale = 1.0;  ///< joint position = scale · q[q_index] + offset (mimic factor)
  double offset = 0.0;
  Eigen::Matrix3d R_parent_joint = Eigen::Matrix3d::Identity();  ///< joint frame in parent
  Eigen::Vector3d p_parent_joint = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();        ///< unit, in the joint (= body) frame
  double mass = 0.0;                                      ///< kg, merged fixed links included
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          ///< in the body frame
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  ///< about com, body axes
  std::vector<int> support;  ///< bodies from the base's first child down to this one
};

/// One independent joint coordinate (mimic joints are not listed).
struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  bool continuous = false;  ///< no position limits
  int body = -1;            ///< body the joint moves
  int q_index = -1;
  int u_index = -1;
  int index = -1;  ///< in Model::joints() and in per-joint vectors (= u_index − 6)
  int leg = -1;    ///< the leg whose chain it is in (kLegNames), −1: base, cabin or arm
  ActuationMode mode = ActuationMode::kTorque;
  bool has_encoder = true;
  JointLimits limits;
};

/// A named frame rigidly attached to a body (every URDF link is one).
struct Frame {
  std::string name;
  int body = -1;
  Eigen::Matrix3d R_body_frame = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_body_frame = Eigen::Vector3d::Zero();
};

/// A body's inertial parameters (Body::mass, com, inertia_com).
struct BodyInertial {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();
};

class Model {
 public:
  int nq() const { return nq_; }
  int nu() const { return nu_; }
  int nJoints() const { return static_cast<int>(joints_.size()); }
  int nBodies() const { return static_cast<int>(bodies_.size()); }
  int nFrames() const { return static_cast<int>(frames_.size()); }

  const std::vector<Body>& bodies() const { return bodies_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<Frame>& frames() const { return frames_; }
  const Body& body(int i) const { return bodies_.at(i); }
  const Joint& joint(int i) const { return joints_.at(i); }
  const Frame& frame(int i) const { return frames_.at(i); }

  /// Index lookups by name; throw std::out_of_range naming the missing entry.
  int jointId(std::string_view name) const;
  int frameId(std::string_view name) const;
  int bodyId(std::string_view name) const;
  bool hasJoint(std::string_view name) const;
  bool hasFrame(std::string_view name) const;

  /// The wheel's rolling radius, from its URDF collision cylinder, m (a model without
  /// `<leg>_WHEEL_CENTER` frames has no wheels).
  double wheelRadius(int leg) const { return wheel_radius_.at(leg); }
  /// The mean over the wheels (the controller's and planner's one radius), m.
  double wheelRadius() const;

  double totalMass() const { return total_mass_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }  ///< in I, m/s²
  /// Base at the origin, level; joints at machine.yaml's nominal posture (0 where unlisted).
  const Eigen::VectorXd& nominalConfiguration() const { return q_nominal_; }
  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }

  /// A copy with other inertial parameters (one per body, in bodies() order) and wheel radii
  /// (one per leg): the same machine built differently, as the twin's may be. Same tree, joints
  /// and frames. std::invalid_argument naming the body or leg where a mass is not positive and
  /// finite, an inertia not symmetric positive definite, or a radius not positive.
  Model withPhysicalParameters(const std::vector<BodyInertial>& inertials,
                               const std::vector<double>& wheel_radii) const;

 private:
  friend class ModelBuilder;

  std::string name_;
  std::string source_;
  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
  std::vector<Frame> frames_;
  int nq_ = 7;
  int nu_ = 6;
  std::vector<double> wheel_radius_;  // per leg
  double total_mass_ = 0.0;
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
  Eigen::VectorXd q_nominal_;
};

/// The base's orientation in a configuration q: its quaternion (q[3..6], x y z w), as stored.
inline Eigen::Quaterniond baseQuaternion(const Eigen::Ref<const Eigen::VectorXd>& q) {
  return Eigen::Quaterniond(q[6], q[3], q[4], q[5]);
}

}  // namespace walkex::model
