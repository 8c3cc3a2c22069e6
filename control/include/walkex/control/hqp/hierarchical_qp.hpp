// Hierarchical (prioritised) least-squares with inequalities: the whole-body controller's solver.
//
// Tasks come in priority levels; each level holds equality tasks A x = b (met in the least-
// squares sense) and inequality tasks lower ≤ D x ≤ upper. Level k is solved in the nullspace
// of all equality tasks above it, so it cannot change their residuals; the inequalities of the
// levels above stay hard, their bounds widened just enough to contain the solution those levels
// found (the slack they needed, clamped ≥ 0), so level k cannot worsen them either.
//
// Per level, with Z an orthonormal basis of the remaining nullspace and x* the solution so far:
//   y = argmin ½‖A Z y − (b − A x*)‖² + ½ε‖N y‖²   s.t. all inequalities of levels ≤ k
//   x* ← x* + Z y;  Z ← Z · null(A Z)
// where N projects on null(AZ). A column-pivoted QR of (AZ)ᵀ with an explicit rank tolerance
// gives both the new nullspace and the objective's triangular factor, so (AZ)ᵀ(AZ) is never
// formed, and ε acts only on directions the task cannot see: a fully determined task comes out
// exact (its minimum-norm least-squares solution), not biased by the regulariser.
//
// Inequalities of a level are hard when they can be met together with those above; only when
// that QP is infeasible does the level add slack variables: it first minimises the violation
// ½‖w‖² alone, then solves its equality tasks with the inequalities relaxed by that w. (So within
// a level, meeting the inequalities comes before the equality tasks: a deliberate choice, see
// docs/hqp.md.) Inequality rows are scaled to unit norm in the nullspace; a row whose projection
// vanishes is constant on the nullspace and is left out rather than reported infeasible.
//
// Storage is sized by the constructor; reset()/add*()/solve() never allocate. Not copyable.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "walkex/control/hqp/dense_qp.hpp"

namespace walkex::control {

struct HqpOptions {
  /// Rank threshold of a level's projected task matrix, relative to its largest pivot.
  double nullspace_tolerance = 1e-9;
  /// ε on the directions a level's task cannot see (they are only bounded by inequalities),
  /// relative to the task rows scaled to unit max norm. Where an inequality couples them to
  /// the task, the task gives up O(ε) relative accuracy.
  double regularization = 1e-9;
  /// A projected inequality row shorter than this fraction of its own norm is constant on the
  /// nullspace.
  double zero_row_tolerance = 1e-9;
  /// Reuse each level's previous active set (the WBC's stack keeps its shape tick to tick).
  bool warm_start = true;
  QpOptions qp;
};

struct HqpLevelResult {
  QpStatus status = QpStatus::kOptimal;
  double equality_residual = 0.0;  ///< ‖A x − b‖ of the level's equality rows, unscaled
  double slack_norm = 0.0;         ///< ‖w‖ of the level's inequality rows (0 when all met)
  bool used_slack = false;         ///< the level's inequalities could not all be met
  /// The levels above' rows were widened by a margin to get past a degenerate vertex.
  bool widened_hard_rows = false;
  int qp_iterations = 0;
  int nullspace_dim = 0;  ///< dimension left for the levels below
  double time_us = 0.0;
};

class HierarchicalQp {
 public:
  using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
  using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

  /// n variables; capacity in levels and in rows over all levels.
  HierarchicalQp(int n, int max_levels, int max_equality_rows, int max_inequality_rows,
                 HqpOptions options = {});
  HierarchicalQp(const HierarchicalQp&) = delete;
  HierarchicalQp& operator=(const HierarchicalQp&) = delete;

  /// Starts a new stack (capacity and warm-start memory kept).
  void reset();
  /// Opens the next (lower-priority) level; tasks added go to it.
  void beginLevel();
  /// A x = b, least squares. Rows are copied once into the solver's storage.
  void addEquality(const MatrixRef& A, const VectorRef& b);
  /// D x ≤ upper.
  void addInequality(const MatrixRef& D, const VectorRef& upper);
  /// lower ≤ D x ≤ upper (±infinity for an open side).
  void addInequality(const MatrixRef& D, const VectorRef& lower, const VectorRef& upper);

  /// Solves the stack. True when every level solved; otherwise x holds the solution of the
  /// levels above the first one that failed (see level(k).status).
  bool solve();

  Eigen::Ref<const Eigen::VectorXd> x() const { return x_; }
  int levels() const { return levels_; }
  const HqpLevelResult& level(int k) const { return results_[k]; }
  /// Per-row slack of level k's inequality rows, in the order they were added.
  Eigen::Ref<const Eigen::VectorXd> slack(int k) const;
  int variables() const { return n_; }

 private:
  bool solveLevel(int k);
  int formObjective(int eb, int me, int r);
  int projectInequalities(int ib, int ie, int r, int& m_hard);
  void setBounds(int m, int m_hard, double hard_margin);
  QpStatus solveInequalities(int k, int r, int m, int m_hard, double margin, HqpLevelResult& res);
  /// Checks D and upper against the solver's width and capacity, stores them; the first row's
  /// index (the caller fills the lower bounds).
  int appendInequalityRows(const MatrixRef& D, const VectorRef& upper);
  int splitNullspace(int me, int r);

  HqpOptions options_;
  int n_, max_levels_, max_eq_, max_in_;
  int levels_ = 0;
  int me_total_ = 0, mi_total_ = 0;
  std::vector<int> eq_begin_, in_begin_;  // per level; end = next level's begin

  Eigen::MatrixXd E_, D_;  // all equality / inequality rows
  Eigen::VectorXd be_, lo_, hi_, lo_relaxed_, hi_relaxed_, slack_;

  Eigen::VectorXd x_;
  Eigen::MatrixXd Z_, Z_next_;  // orthonormal nullspace bases (n × r), ping-pong
  int r_ = 0;

  // Level workspaces.
  Eigen::MatrixXd W_;   // the level's objective factor (top r × r) and QR scratch below
  Eigen::MatrixXd T_;   // (AZ)ᵀ for the nullspace QR
  Eigen::MatrixXd P_;   // projected inequality rows
  Eigen::MatrixXd Rs_;  // factor of the slack problem
  Eigen::VectorXd g_, bp_, lq_, uq_, tau_, colnorm_, col_, ex_, dx_, dnorm_, pnorm_;
  Eigen::VectorXd gs_, lqs_, uqs_;
  Eigen::MatrixXd Ps_;  // rows of the slack problem
  std::vector<int> perm_, kept_;
  Eigen::MatrixXd empty_rows_;
  Eigen::VectorXd empty_vec_;

  std::vector<DenseQp> qp_;  // one per level: each keeps its own warm start
  DenseQp slack_qp_;
  std::vector<HqpLevelResult> results_;
};

}  // namespace walkex::control
