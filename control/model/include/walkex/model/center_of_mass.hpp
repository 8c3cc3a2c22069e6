// Centre of mass of the whole machine and its Jacobian (v_com = J_com u).
#pragma once

#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"

namespace walkex::model {

/// data.com in I. Requires forwardKinematics(q).
void centerOfMass(const Model& model, Data& data);
/// data.J_com (3 × n_u) and data.com. Requires forwardKinematics(q).
void centerOfMassJacobian(const Model& model, Data& data);

}  // namespace walkex::model
