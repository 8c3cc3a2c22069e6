// A dense, strictly convex QP solver: the building block of the hierarchical solver.
//
//   min ½ xᵀGx + gᵀx   s.t.   C x = d,   lower ≤ A x ≤ upper,   lb ≤ x ≤ ub
//
// Method: Goldfarb–Idnani's dual active-set algorithm (Math. Programming 27, 1983). It starts
// at the unconstrained minimum and adds the most violated constraint at a time, keeping the
// multipliers of the active set non-negative, so every iterate is the optimum of a relaxed
// problem. Why this method: it needs no feasible start (the hierarchical levels have none
// cheaply), it takes the factor of G directly (the hierarchical levels have it from a QR of the
// task matrix, so GᵀG is never formed), the active sets of small WBC problems are reached in a
// handful of steps, and it proves infeasibility when no step is possible.
//
// Two-sided rows and simple bounds are native: a row enters the active set on the side it
// violates, a bound costs no matrix-vector product. Infinite entries of lower/upper/lb/ub mean
// "no constraint". All storage is sized by the constructor; solve() never allocates.
//
// Not copyable (large workspaces); movable.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace walkex::control {

enum class QpStatus {
  kOptimal,              ///< x is optimal and satisfies every constraint within tolerance
  kRedundantEqualities,  ///< optimal, but linearly dependent (consistent) equalities were skipped
  kInfeasible,           ///< proven infeasible: the constraints admit no x
  kIterationLimit,       ///< max_iterations reached; x is not a solution
  kNumericalFailure,     ///< the final check found a constraint violated; x is not a solution
  kInvalidInput,         ///< sizes beyond capacity, G not positive definite, lower > upper, NaN
};

const char* toString(QpStatus status);
/// True where x() is a solution: kOptimal and kRedundantEqualities.
inline bool hasSolution(QpStatus s) {
  return s == QpStatus::kOptimal || s == QpStatus::kRedundantEqualities;
}

struct QpOptions {
  int max_iterations = 500;
  /// A constraint counts as satisfied within tol · max(1, |rhs|) of its (row-normalised) bound.
  double feasibility_tolerance = 1e-9;
  /// A constraint normal is dependent on the active ones when the part of it the active set
  /// cannot reach is below this fraction of its norm (in the metric of G).
  double dependence_tolerance = 1e-11;
};

class DenseQp {
 public:
  using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
  using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

  /// Capacity: variables, equality rows, general (two-sided) rows.
  DenseQp(int max_variables, int max_equalities, int max_rows, QpOptions options = {});
  DenseQp(const DenseQp&) = delete;
  DenseQp& operator=(const DenseQp&) = delete;
  DenseQp(DenseQp&&) = default;
  DenseQp& operator=(DenseQp&&) = default;

  /// G symmetric positive definite (n × n). Pass 0-row C/A and 0-size lb/ub for none.
  QpStatus solve(const MatrixRef& G, const VectorRef& g, const MatrixRef& C, const VectorRef& d,
                 const MatrixRef& A, const VectorRef& lower, const VectorRef& upper,
                 const VectorRef& lb, const VectorRef& ub);
  /// The same with G given as an upper-triangular factor R, G = RᵀR (from a QR of the stacked
  /// task matrix): GᵀG is never formed and the condition number is not squared.
  QpStatus solveFactored(const MatrixRef& R, const VectorRef& g, const MatrixRef& C,
                         const VectorRef& d, const MatrixRef& A, const VectorRef& lower,
                         const VectorRef& upper, const VectorRef& lb, const VectorRef& ub);

  /// Start the next solve from the previous active set (when its sizes match). Off by default.
  void setWarmStart(bool on) { warm_start_ = on; }

  Eigen::Ref<const Eigen::VectorXd> x() const { return x_.head(n_); }
  /// Multipliers with Gx + g = Cᵀλ_eq + Aᵀλ_rows + λ_bounds: λ_rows > 0 where the lower side is
  /// active, < 0 where the upper side is; likewise for bounds.
  Eigen::Ref<const Eigen::VectorXd> equalityMultipliers() const { return lambda_eq_.head(me_); }
  Eigen::Ref<const Eigen::VectorXd> rowMultipliers() const { return lambda_rows_.head(mi_); }
  Eigen::Ref<const Eigen::VectorXd> boundMultipliers() const { return lambda_bounds_.head(nb_); }
  double objective() const { return objective_; }
  int iterations() const { return iterations_; }
  int activeCount() const { return q_; }
  QpStatus status() const { return status_; }

 private:
  QpStatus run(const VectorRef& g, const MatrixRef& C, const VectorRef& d, const MatrixRef& A,
               const VectorRef& lower, const VectorRef& upper, const VectorRef& lb,
               const VectorRef& ub);
  bool checkSizes(Eigen::Index n, const MatrixRef& C, const VectorRef& d, const MatrixRef& A,
                  const VectorRef& lower, const VectorRef& upper, const VectorRef& lb,
                  const VectorRef& ub);

  // Constraint ids: [0, me) equalities; then 2 per row (lower, upper); then 2 per bound.
  double normalDot(int id, const Eigen::Ref<const Eigen::VectorXd>& v) const;
  double rhs(int id) const;
  void computeStep(int id, bool with_direction = true);  // d_ = Jᵀn [, z_ = J₂d₂, r_ = R⁻¹d₁]
  bool addToActiveSet(int id);
  void dropFromActiveSet(int position);
  void solveFace();  // x, u on the current active face (warm start)
  void warmStart();  // the previous active set on, negative multipliers released
  bool isEquality(int id) const { return id < me_; }
  double violation(int id) const;  // > 0 when violated, normalised by the row norm
  void refreshRowValues();         // ax_ = A x
  int mostViolated();
  double normOf(int id) const;  // of the constraint's normal: the row's length, 1 for a bound
  /// How far `id` may be violated: factor · tolerance · max(1, |rhs| / ‖normal‖), as mostViolated
  /// judges it.
  double allowance(int id, double factor) const;
  bool allConstraintsMet();               // within 10× the feasibility tolerance
  double scaleOf(int id) const;           // max(‖normal‖, |rhs|)
  bool isViolated(int id) const;          // beyond the feasibility tolerance (x, A x current)
  bool provesInfeasibility(int p) const;  // after computeStep(p) found no step
  void refineOnFace();                    // one step of iterative refinement onto the active face
  QpStatus finish(QpStatus candidate, const VectorRef& g);

  QpOptions options_;
  int max_n_, max_eq_, max_rows_;
  int n_ = 0, me_ = 0, mi_ = 0, nb_ = 0;
  bool warm_start_ = false;
  QpStatus status_ = QpStatus::kInvalidInput;
  double objective_ = 0.0;
  int iterations_ = 0;

  // Problem views for the current solve (valid only inside solve).
  const MatrixRef* C_ = nullptr;
  const MatrixRef* A_ = nullptr;
  const VectorRef* d_rhs_ = nullptr;
  const VectorRef* lower_ = nullptr;
  const VectorRef* upper_ = nullptr;
  const VectorRef* lb_ = nullptr;
  const VectorRef* ub_ = nullptr;

  Eigen::MatrixXd L_;  // lower factor of G (G = LLᵀ), kept for the objective value
  Eigen::MatrixXd J_;  // L⁻ᵀ Q
  Eigen::MatrixXd R_;  // upper triangle: R of the active normals
  Eigen::VectorXd x_, x0_, step_d_, z_, r_, u_, tmp_;
  Eigen::VectorXd row_norm_;  // per general row
  Eigen::VectorXd lambda_eq_, lambda_rows_, lambda_bounds_;
  Eigen::VectorXd ax_;       // A x for the violation scan
  std::vector<int> active_;  // constraint ids in R's column order
  std::vector<int> previous_active_;
  std::vector<char> is_active_;
  int q_ = 0;
  int prev_n_ = -1, prev_me_ = -1, prev_mi_ = -1, prev_nb_ = -1;
  int redundant_ = 0;
};

}  // namespace walkex::control
