// Recursive Newton–Euler inverse dynamics (Featherstone, RBDA ch. 5.3): τ = M(q)u̇ + h(q, u),
// with gravity as a fictitious base acceleration and mimic joints as in crba.hpp.
#pragma once

#include <Eigen/Core>

#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"

namespace walkex::model {

/// h(q, u) = Coriolis + centrifugal + gravity into data.h. Requires forwardKinematics(q, u).
void nonlinearEffects(const Model& model, Data& data);

/// Full inverse dynamics into data.tau. Runs forwardKinematics(q, u) itself.
void rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
          const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& ud);

}  // namespace walkex::model
