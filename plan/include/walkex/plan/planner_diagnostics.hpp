// Diagnoses of the planner's problems, not plans (the tests and benchmarks use them; `walkex
// plan --leave-out` is the CLI's): Ipopt's derivative checker on the drive or step problem, the
// Lagrangian's Hessian against differences of its gradient, Ipopt on a plan's local QP.
#pragma once

#include <Eigen/Core>

#include "walkex/plan/nlp/hessian_check.hpp"
#include "walkex/plan/nlp/ipopt_solver.hpp"
#include "walkex/plan/planner.hpp"

namespace walkex::plan {

class PlannerDiagnostics {
 public:
  /// On `planner`'s problems: its model, map and configuration (it must outlive this).
  explicit PlannerDiagnostics(const Planner& planner);
  /// Ipopt's derivative checker on the drive problem (no solve): errors and the entries named.
  nlp::SolveReport checkDerivatives(const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                    int intervals) const;
  /// Ipopt's derivative checker on the step problem: swing clearance, the stance triangles'
  /// stability, lifted wheels free of the rolling constraints; at the point `warm_iterations`
  /// Ipopt iterations from the straight-line guess (0: at the guess).
  nlp::SolveReport checkDerivatives(const Eigen::VectorXd& q_start, const StepGoal& goal,
                                    int warm_iterations) const;
  /// The Lagrangian's Hessian (ipopt.hessian: exact) of the drive / step problem against central
  /// differences of its gradient, with multipliers drawn N(0, 1) from `seed`; the step problem at
  /// the point `warm_iterations` in. `with_constraints` false: the costs' Hessian alone is
  /// compared with the whole Lagrangian's differences (which must then fail).
  nlp::HessianCheck checkHessian(const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                 int intervals, unsigned seed, bool with_constraints = true) const;
  nlp::HessianCheck checkHessian(const Eigen::VectorXd& q_start, const StepGoal& goal,
                                 int warm_iterations, unsigned seed) const;
  /// Ipopt on the local QP of `at`'s problem (nlp/local_qp.hpp): the drive's or the step's costs
  /// with its constraints linearized at `at`'s nodes, started from the same straight-line guess
  /// as the plan's own solve. `at` must be a converged plan of this goal; it is then the QP's
  /// solution, and the QP's solve is the floor under the NLP's (docs/plan-decisions.md).
  struct LocalQpSolve {
    nlp::SolveReport report;
    Eigen::MatrixXd x, xd;  ///< the QP's solution nodes, as Plan::x, Plan::xd
  };
  LocalQpSolve localQp(const Eigen::VectorXd& q_start, const DriveGoal& goal, const Plan& at,
                       const nlp::IpoptOptions& options) const;
  LocalQpSolve localQp(const Eigen::VectorXd& q_start, const StepGoal& goal, const Plan& at,
                       const nlp::IpoptOptions& options) const;

 private:
  const Planner& planner_;
};

}  // namespace walkex::plan
