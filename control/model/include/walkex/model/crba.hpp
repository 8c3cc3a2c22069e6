// Composite Rigid Body Algorithm: the joint-space mass matrix M(q) (Featherstone, RBDA ch. 6.2),
// generalised to mimic joints: a body moved by a mimic contributes to its master's row/column,
// scaled by the multiplier, so M is exactly the mass matrix in the independent coordinates.
#pragma once

#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"

namespace walkex::model {

/// Writes data.M (full, symmetric) and data.Yc. Requires forwardKinematics(q).
void massMatrix(const Model& model, Data& data);

/// 1/(M⁻¹)_jj at the nominal posture, per independent joint (Model::joints() order): the lightest
/// inertia each joint can move, every other joint free. What the controller's impedance, the
/// twin's seal bristles and its end stops are scaled by.
Eigen::VectorXd lightestJointInertias(const Model& model);

}  // namespace walkex::model
