// Solving a Problem with Ipopt: a fresh IpoptApplication per solve (no sticky failure states),
// MUMPS or our normal-equations KKT solver, limited-memory Hessian, options from IpoptOptions (YAML
// in the planner's config).
#pragma once

#include <array>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include "walkex/plan/nlp/duals.hpp"
#include "walkex/plan/nlp/normal_equations.hpp"
#include "walkex/plan/nlp/problem.hpp"

namespace walkex::plan::nlp {

/// MUMPS's fill-reducing orderings by name, with Ipopt's mumps_pivot_order for each.
inline constexpr std::array<std::pair<const char*, int>, 7> kMumpsOrderings = {
    {{"amd", 0}, {"amf", 2}, {"scotch", 3}, {"pord", 4}, {"metis", 5}, {"qamd", 6}, {"auto", 7}}};

struct IpoptOptions {
  double tolerance = 1e-6, constraint_tolerance = 1e-6;
  int max_iterations = 500;
  /// Ipopt stops early, "Solved_To_Acceptable_Level", once this many iterations in a row meet
  /// these looser tolerances (the constraint violation one stays strict).
  double acceptable_tolerance = 1e-6, acceptable_constraint_tolerance = 1e-6;
  int acceptable_iterations = 15;
  double acceptable_objective_change =
      1e20;  ///< relative change per iteration that counts as settled
  std::string mu_strategy = "adaptive";
  std::string mu_oracle =
      "quality-function";              ///< adaptive μ: how the next μ is chosen (Ipopt's default)
  std::string alpha_for_y = "primal";  ///< the constraint multipliers' step size (Ipopt's default)
  std::string linear_solver = "mumps";
  /// MUMPS's fill-reducing ordering (Ipopt's mumps_pivot_order): amd, amf, scotch, pord, metis,
  /// qamd, or auto (Ipopt's default, MUMPS's choice). On the drive's KKT matrix AMD's factors
  /// took 3.3 ms a factorization against auto's 3.8 (docs/plan-decisions.md "MUMPS's ordering").
  std::string mumps_ordering = "auto";
  int print_level = 0;
  /// Iterative refinement steps on every linear solve at least (Ipopt's min_refinement_steps,
  /// its default 1); more are taken where the residual asks for them. 0 spared the drive a
  /// quarter of its solves (39 → 29), the same iterations.
  int min_refinement_steps = 1;
  /// "limited-memory" (L-BFGS); "cost" — the costs' exact Hessian with the constraints'
  /// curvature left out (a Gauss–Newton-like step; every cost must provide its Hessian); or
  /// "exact" — the Lagrangian's (every cost and constraint set must provide theirs).
  /// derivative_test checks first derivatives whichever it is (the Hessian: nlp/hessian_check.hpp).
  std::string hessian = "limited-memory";
  int limited_memory_history = 6;  ///< L-BFGS pairs kept (Ipopt's default 6)
  /// How the L-BFGS term enters the step: "sherman-morrison" (Ipopt's default: the KKT matrix
  /// without it, then 2·history extra solves per factorization for the low-rank correction) or
  /// "extended" (its factors as extra rows and columns of one KKT matrix: one factorization and
  /// no extra solves). docs/plan-decisions.md has both measured.
  std::string limited_memory_aug_solver = "sherman-morrison";
  /// A QP (linear constraints, quadratic cost; nlp/local_qp.hpp): Ipopt evaluates the Jacobian
  /// and the Hessian once (jac_c_constant, jac_d_constant, hessian_constant).
  bool quadratic_problem = false;
  bool mehrotra = false;  ///< Mehrotra's predictor-corrector (Ipopt's mehrotra_algorithm, meant for
                          ///< LPs and convex QPs)
  /// Ipopt's first-order derivative checker at the start point instead of a solve: its verdict in
  /// SolveReport::derivative_errors / derivative_report.
  bool derivative_test = false;
  /// The Newton finish (docs/plan-decisions.md "A Newton finish"): after this many limited-memory
  /// iterations the solve goes on from its primal-dual point with the Lagrangian's exact Hessian
  /// (MUMPS), which a limited-memory solve's long tail does not reach in hundreds. A solve given
  /// multipliers to start from (a replan) starts there. 0: off. Needs hessian limited-memory and
  /// every cost's and constraint set's Hessian.
  int newton_after = 0;
  /// In the exact Hessian, a constraint sample whose multipliers are all at most this in magnitude
  /// adds no curvature (ConstraintSet::setHessianMultiplierFloor): an inactive inequality's
  /// multiplier goes to zero with the barrier parameter, and so would its term.
  double hessian_multiplier_floor = 0.0;
  /// A constraint set's own floor, by name, over hessian_multiplier_floor: the drive's
  /// self-collision row adds its curvature only where its multiplier exceeds 1, that is where it
  /// is active (docs/plan-decisions.md "The self-collision row's curvature in the drive").
  std::map<std::string, double> hessian_multiplier_floors;
  /// With the exact Hessian, constraint sets (by name) whose curvature it leaves out, entries and
  /// all (Problem::setHessianWithout): for sets inactive at a maneuver's solutions, whose
  /// curvature only makes the KKT matrix denser (docs/plan-decisions.md "A sparser Hessian for the
  /// drive").
  std::vector<std::string> hessian_without;
  /// With an exact Hessian, Ipopt's inertia correction: the δ_x it tries first where the last
  /// iteration needed none (first_hessian_perturbation), and the factor between its trials
  /// (perturb_inc_fact_first and perturb_inc_fact). Ipopt's 1e-4, then ×100, then ×8 overshoot
  /// the 0.01–1 that the Newton phase far from an optimum needs by up to a hundredfold, and its
  /// steps are then gradient-like (docs/plan-decisions.md "The Newton phase's regularization"). 0:
  /// Ipopt's.
  double hessian_perturbation_first = 0.0, hessian_perturbation_increase = 0.0;
  /// With an exact Hessian, the inertia correction carried over (0: off): after a step that
  /// needed δ_x, a third of it (Ipopt's perturb_dec_fact, its own second trial) is added to the
  /// next Hessian's diagonal before Ipopt sees it, down to this δ and then no more. Ipopt tries
  /// every iteration without δ first; the drive's first Newton steps each needed a third of the
  /// last one's, so that was a factorization thrown away per step (docs/plan-decisions.md "The
  /// inertia correction, carried over").
  double hessian_regularization_carry_until = 0.0;
  /// "always": δ_c on the constraints' block of every KKT matrix (Ipopt's perturb_always_cd, δ_c =
  /// 1e-8 μ^¼); "when-singular" (Ipopt's): only after a factorization found it singular. The
  /// drive's first KKT matrix is near singular at the straight-line guess: without δ_c MUMPS
  /// misjudged its inertia twice and factored it three times (docs/plan-decisions.md "No rows at
  /// the fixed start").
  std::string jacobian_regularization = "when-singular";
  /// A primal-dual start (solve()'s `start`): the barrier parameter to start from and how far
  /// the start and its multipliers are pushed inside their bounds (Ipopt's warm_start_* options).
  double warm_start_mu = 1e-6, warm_start_push = 1e-8;
  double derivative_test_tolerance = 1e-4;
  double derivative_test_perturbation = 1e-7;  ///< forward differences: 1e-8 (Ipopt's default) lets
                                               ///< round-off of |g| ~ 1e3 rows show as 1e-4 errors
  /// Asked after every iteration: true ends the solve at that iterate (Ipopt's
  /// User_Requested_Stop; SolveReport::stopped). `walkex plan` and `run` ask for a SIGTERM.
  std::function<bool()> stop;
};

/// `base` made for a QP (nlp/local_qp.hpp): its exact Hessian, evaluated once with the Jacobian,
/// and MUMPS: our normal-equations solver needs the diagonal primal block of a limited-memory
/// Hessian, which a QP's exact one is not.
inline IpoptOptions forQuadraticProblem(IpoptOptions base) {
  base.hessian = "exact";
  base.quadratic_problem = true;
  base.linear_solver = "mumps";
  base.hessian_without.clear();  // the QP's constraints are linear
  return base;
}

struct SolveReport {
  std::string status;    ///< Ipopt's return status, e.g. "Solve_Succeeded"
  bool stopped = false;  ///< IpoptOptions::stop ended it
  bool success = false;
  int iterations = 0;
  double solve_time_s = 0.0;
  /// Of it, in the problem's own evaluations (costs, constraints, their derivatives); the rest is
  /// Ipopt and its linear solver.
  double evaluation_time_s = 0.0;
  std::string linear_solver;  ///< the options' linear_solver
  /// With linear_solver normal-equations: of it, in that solver (analysis, factorizations,
  /// solves); −1 with MUMPS, whose time is not seen from here. `kkt` has the solver's counts.
  double linear_solver_s = -1.0;
  KktStats kkt;
  double final_cost = 0.0, max_constraint_violation = 0.0;
  Duals duals;  ///< at the last iterate: what a later solve of the same problem can start from
  /// The iterations with the exact Hessian (in `iterations` too: all of them with hessian exact,
  /// the Newton phase's with the Newton finish), and each phase's Hessian, linear solver,
  /// iterations and status, e.g. "limited-memory/mumps 60
  /// Maximum_Iterations_Exceeded; exact/mumps 33 Solve_Succeeded".
  int newton_iterations = 0;
  std::string phases;
  /// The iterations whose step the inertia correction regularized (δ_x > 0: Progress's
  /// regularization, carried over or Ipopt's), in `iterations` too: where a Newton phase's steps
  /// were not Newton's.
  int regularized_iterations = 0;
  int derivative_errors = -1;     ///< with derivative_test: entries beyond the tolerance
  std::string derivative_report;  ///< with derivative_test: Ipopt's lines naming them
};

/// Where a solve is, after each of Ipopt's iterations (its intermediate callback).
struct Progress {
  int iteration = 0;
  double cost = 0.0;                  ///< the objective at the iterate
  double constraint_violation = 0.0;  ///< Ipopt's inf_pr
  double dual_infeasibility = 0.0;    ///< Ipopt's inf_du
  double seconds = 0.0;               ///< since the solve started
  /// The δ_x on the Hessian's diagonal for the step to this iterate: its inertia correction,
  /// Ipopt's (its lg(rg)) and the part carried over (IpoptOptions::
  /// hessian_regularization_carry_until). 0 where none was needed, and with a limited-memory
  /// Hessian nearly always.
  double regularization = 0.0;
  double carried = 0.0;  ///< of it, the part carried over from the step before
};
using ProgressFn = std::function<void(const Progress&)>;

/// Solves from the sets' values; on return they hold the last iterate (warm start for the next).
/// `progress`, when set, is called after every iteration. `start`, when set, are multipliers to
/// start from with the sets' values (a primal-dual warm start; a previous solve's of a problem
/// of the same rows and variables, or std::invalid_argument).
SolveReport solve(Problem& problem, const IpoptOptions& options = {},
                  const ProgressFn& progress = {}, const Duals* start = nullptr);

}  // namespace walkex::plan::nlp
