// Forward kinematics: placements of every body and frame, body twists and bias accelerations.
// (Featherstone, "Rigid Body Dynamics Algorithms", ch. 3–4; spatial vectors as in data.hpp.)
#pragma once

#include <Eigen/Core>

#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"
#include "walkex/model/types.hpp"

namespace walkex::model {

/// Placements, joint motion vectors and body inertias about O. Sets kinematics_level = 1.
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);
/// Also body twists and bias accelerations (u̇ = 0, no gravity). Sets kinematics_level = 2.
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& u);

/// Twist [v; ω] of a frame's origin. Requires forwardKinematics(q, u).
Vector6d frameVelocity(const Model& model, const Data& data, int frame, ReferenceFrame ref);

}  // namespace walkex::model
