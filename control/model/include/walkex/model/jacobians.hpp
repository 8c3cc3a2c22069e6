// Frame Jacobians J (6 × n_u, rows [linear; angular]) with [v; ω]_frame = J u, and the bias
// acceleration J̇u = d/dt(J(q)) u, so that d/dt([v; ω]) = J u̇ + J̇u in the same axes.
#pragma once

#include <Eigen/Core>

#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"
#include "walkex/model/types.hpp"

namespace walkex::model {

/// Requires forwardKinematics(q). J must be 6 × n_u; it is overwritten.
void frameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame ref,
                   Eigen::Ref<Matrix6Xd> J);

/// Requires forwardKinematics(q, u). World-aligned: the classical acceleration of the frame's
/// origin and the angular acceleration for u̇ = 0. Local: the same derivative of the local
/// twist, which is the frame's spatial acceleration in its own axes.
Vector6d frameBiasAcceleration(const Model& model, const Data& data, int frame, ReferenceFrame ref);

}  // namespace walkex::model
