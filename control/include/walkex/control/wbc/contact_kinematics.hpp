// Kinematics of the wheels' contact points as the whole-body controller sees them: the point
// under each wheel centre along the terrain normal, fixed to the (non-spinning) wheel frame W,
// its Jacobian and bias acceleration, and the wheel's rolling frame (e_x along the rolling
// direction, e_y the axle's projection, n the normal).
#pragma once

#include <array>

#include <Eigen/Core>

#include "walkex/interface/reference.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"
#include "walkex/model/types.hpp"

namespace walkex::control {

struct WheelContactKinematics {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     ///< contact point in I
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< of that point (frame-W-fixed), I
  Eigen::Vector3d e_x = Eigen::Vector3d::UnitX(), e_y = Eigen::Vector3d::UnitY(),
                  normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();           ///< angular velocity of W, I
  Eigen::Vector3d frame_velocity = Eigen::Vector3d::Zero();  ///< of W's origin (the hub), I
  double yaw = 0.0;                                      ///< heading of e_x about the normal (z)
  model::Matrix3Xd J;                                    ///< 3 × n_u: v_point = J u
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();        ///< J̇u
  model::Vector6d frame_bias = model::Vector6d::Zero();  ///< of W itself [a; α]
  model::Matrix6Xd J_frame;                              ///< of W itself, world-aligned
};

class ContactKinematics {
 public:
  ContactKinematics(const model::Model& model, double wheel_radius);
  /// Requires forwardKinematics(q, u) on `data`. `normals` are the terrain normals the
  /// controller assumes under each wheel (unit).
  void update(const model::Data& data,
              const std::array<Eigen::Vector3d, interface::kLegs>& normals);
  /// The same wheels' points along other normals, reusing `same_frames`' frame Jacobians, bias
  /// accelerations and twists (updated on the same `data`) instead of computing them again.
  void update(const ContactKinematics& same_frames, const model::Data& data,
              const std::array<Eigen::Vector3d, interface::kLegs>& normals);
  const WheelContactKinematics& wheel(int leg) const { return wheels_[leg]; }
  int frame(int leg) const { return frames_[leg]; }
  double radius() const { return radius_; }

 private:
  void place(int leg, const model::Data& data, const Eigen::Vector3d& normal);

  const model::Model& model_;
  double radius_;
  std::array<int, interface::kLegs> frames_{};
  std::array<WheelContactKinematics, interface::kLegs> wheels_;
};

}  // namespace walkex::control
