// The local QP of a Problem at a point x*: the same variables, bounds and costs, every constraint
// row replaced by its linearization at x*. When every cost is quadratic (the planner's are) and x*
// is a KKT point of the problem, x* is a KKT point of this convex QP too, so the QP has the same
// solution, size and sparsity as the problem — without its curvature in the constraints. How
// fast Ipopt solves it is how fast Ipopt could solve the problem at best (docs/plan-decisions.md
// "How fast Ipopt can be here").
#pragma once

#include "walkex/plan/nlp/problem.hpp"

namespace walkex::plan::nlp {

/// `problem`'s local QP at `at` (its whole decision vector). The QP's variable sets are copies
/// (start values included); its costs refer to `problem`'s, which must outlive it.
Problem localQp(Problem& problem, const Eigen::VectorXd& at);

}  // namespace walkex::plan::nlp
