// A check of the Lagrangian's Hessian that Ipopt's own second-order checker cannot do in test
// time: its search over the Hessian's entries is quadratic (166 s on the 3-interval drive problem).
// Here the whole Hessian, densely, against central differences of ∇f + Jᵀλ — the problem's
// first derivatives, which Ipopt's first-order checker vouches for.
#pragma once

#include <string>

#include <Eigen/Core>

#include "walkex/plan/nlp/problem.hpp"

namespace walkex::plan::nlp {

struct HessianCheck {
  double worst = 0.0;  ///< largest |H − H_fd| / (1 + |H_fd|) over every entry, declared or not
  int row = -1, col = -1;  ///< where
  int beyond = 0;          ///< entries (lower triangle) beyond the tolerance
  int undeclared = 0;      ///< of those, entries the structure does not declare
  std::string describe() const;
};

/// ∇²f + Σ λ_i ∇²g_i at x, as the problem gives it (`with_constraints` false: the costs' alone,
/// what ipopt.hessian "cost" hands Ipopt), against central differences (step h) of ∇f + Jᵀλ.
HessianCheck checkLagrangianHessian(Problem& problem, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& lambda, bool with_constraints = true,
                                    double h = 1e-6, double tolerance = 1e-4);

}  // namespace walkex::plan::nlp
