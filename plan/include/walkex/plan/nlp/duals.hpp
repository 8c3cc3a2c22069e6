// A solve's multipliers, what a primal-dual warm start of the same problem starts from
// (nlp::solve's `start`; plan_nodes.json's "multipliers").
#pragma once

#include <Eigen/Core>

namespace walkex::plan::nlp {

/// The multipliers of the variables' lower and upper bounds (Ipopt's z_L, z_U) and of the
/// constraints (λ), in the problem's order.
struct Duals {
  Eigen::VectorXd lower, upper, constraints;
  bool empty() const { return constraints.size() == 0 && lower.size() == 0; }
  /// Whether they are of a problem with these many variables and constraints.
  bool fit(Eigen::Index variables, Eigen::Index constraint_rows) const {
    return lower.size() == variables && upper.size() == variables &&
           constraints.size() == constraint_rows;
  }
};

}  // namespace walkex::plan::nlp
