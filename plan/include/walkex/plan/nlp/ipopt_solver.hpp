// Solving a Problem with Ipopt: a fresh IpoptApplication per solve (no sticky failure states),
// MUMPS, limited-memory Hessian, options from IpoptOptions (YAML in the planner's config).
#pragma once

#include <string>

#include "walkex/plan/nlp/problem.hpp"

namespace walkex::plan::nlp {

struct IpoptOptions {
  double tolerance = 1e-6, constraint_tolerance = 1e-6;
  int max_iterations = 500;
  std::string mu_strategy = "adaptive";
  std::string linear_solver = "mumps";
  int print_level = 0;
  /// Ipopt's first-order derivative checker at the start point instead of a solve: its verdict in
  /// SolveReport::derivative_errors / derivative_report.
  bool derivative_test = false;
  double derivative_test_tolerance = 1e-4;
  double derivative_test_perturbation = 1e-8;
};

struct SolveReport {
  std::string status;   ///< Ipopt's return status, e.g. "Solve_Succeeded"
  bool success = false;
  int iterations = 0;
  double solve_time_s = 0.0;
  double final_cost = 0.0, max_constraint_violation = 0.0;
  int derivative_errors = -1;     ///< with derivative_test: entries beyond the tolerance
  std::string derivative_report;  ///< with derivative_test: Ipopt's lines naming them
};

/// Solves from the sets' values; on return they hold the last iterate (warm start for the next).
SolveReport solve(Problem& problem, const IpoptOptions& options = {});

}  // namespace walkex::plan::nlp
