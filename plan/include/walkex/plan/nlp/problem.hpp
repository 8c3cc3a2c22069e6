// The planner's NLP layer over Ipopt's TNLP (ifopt is not in Debian): variable sets, constraint
// sets and cost terms, one class per physical idea, each owning its block of the Jacobian.
//
// Sparsity is structural: a component declares its nonzeros once, before the solve
// (jacobianStructure, from its sizes alone, never from values — a structure that changed with the
// values would crash Ipopt), and fills their values in the same order on every evaluation.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace walkex::plan::nlp {

constexpr double kInfinity = 1e19;  ///< Ipopt's "no bound"

/// A named block of the decision vector.
struct VariableSet {
  std::string name;
  Eigen::VectorXd values, lower, upper;  ///< start values and bounds (±kInfinity: none)
  VariableSet(std::string n, int size)
      : name(std::move(n)),
        values(Eigen::VectorXd::Zero(size)),
        lower(Eigen::VectorXd::Constant(size, -kInfinity)),
        upper(Eigen::VectorXd::Constant(size, kInfinity)) {}
  int size() const { return static_cast<int>(values.size()); }
};

/// The decision vector as the components see it: each set by name (resolved once to an index).
class Variables {
 public:
  Variables(const std::vector<VariableSet>& sets, const double* x) : sets_(sets), x_(x) {}
  int index(const std::string& name) const;
  int offset(int set) const;
  Eigen::Map<const Eigen::VectorXd> segment(int set) const;

 private:
  const std::vector<VariableSet>& sets_;
  const double* x_;
};

/// One nonzero of a component's Jacobian: its row within the component, and the variable's set
/// and index within that set.
struct Nonzero {
  int row, set, index;
};

class ConstraintSet {
 public:
  explicit ConstraintSet(std::string name) : name_(std::move(name)) {}
  virtual ~ConstraintSet() = default;
  const std::string& name() const { return name_; }
  virtual int rows() const = 0;
  virtual void bounds(Eigen::Ref<Eigen::VectorXd> lower,
                      Eigen::Ref<Eigen::VectorXd> upper) const = 0;
  /// Called once, before the solve, with the problem's sets (look their indices up here).
  virtual void jacobianStructure(const std::vector<VariableSet>& sets,
                                 std::vector<Nonzero>& nz) const = 0;
  virtual void evaluate(const Variables& x, Eigen::Ref<Eigen::VectorXd> g) const = 0;
  /// The values of jacobianStructure's nonzeros, in its order.
  virtual void jacobian(const Variables& x, double* values) const = 0;
  /// Optional second derivatives of λᵀg (λ: this set's multipliers, rows() of them): whether the
  /// set gives them (a linear set gives an empty structure), their lower triangle's entries
  /// (row ≥ col, indices into the whole decision vector) declared once, structurally, then their
  /// values in that order.
  virtual bool hasHessian() const { return false; }
  virtual void hessianStructure(const std::vector<VariableSet>&,
                                std::vector<std::pair<int, int>>&) const {}
  virtual void hessianValues(const Variables&, const double* /*lambda*/, double* /*values*/) const {
  }
  /// A set may leave out the curvature of rows whose multipliers are at most this in magnitude
  /// (Problem::setHessianMultiplierFloor; 0: only exact zeros).
  void setHessianMultiplierFloor(double floor) { multiplier_floor_ = floor; }
  double hessianMultiplierFloor() const { return multiplier_floor_; }

 private:
  std::string name_;
  double multiplier_floor_ = 0.0;
};

class CostTerm {
 public:
  explicit CostTerm(std::string name) : name_(std::move(name)) {}
  virtual ~CostTerm() = default;
  const std::string& name() const { return name_; }
  virtual double evaluate(const Variables& x) const = 0;
  /// Adds ∂cost/∂x into `gradient` (the whole decision vector's size).
  virtual void addGradient(const Variables& x, Eigen::Ref<Eigen::VectorXd> gradient) const = 0;
  /// Optional second derivatives: the lower triangle's entries (row ≥ col, indices into the whole
  /// decision vector), declared once, structurally; then their values in that order.
  virtual bool hasHessian() const { return false; }
  virtual void hessianStructure(const std::vector<VariableSet>&,
                                std::vector<std::pair<int, int>>&) const {}
  virtual void hessianValues(const Variables&, double*) const {}

 private:
  std::string name_;
};

class Problem {
 public:
  /// Returns the set's index.
  int addVariables(VariableSet set);
  void addConstraints(std::unique_ptr<ConstraintSet> c);
  void addCost(std::unique_ptr<CostTerm> c);

  const std::vector<VariableSet>& variableSets() const { return sets_; }
  std::vector<VariableSet>& variableSets() { return sets_; }
  int variableCount() const;
  int constraintCount() const;
  int jacobianNonzeros();
  const std::vector<std::unique_ptr<ConstraintSet>>& constraints() const { return constraints_; }
  const std::vector<std::unique_ptr<CostTerm>>& costs() const { return costs_; }

  // The whole problem, as Ipopt asks for it.
  void bounds(Eigen::Ref<Eigen::VectorXd> x_lower, Eigen::Ref<Eigen::VectorXd> x_upper,
              Eigen::Ref<Eigen::VectorXd> g_lower, Eigen::Ref<Eigen::VectorXd> g_upper) const;
  void start(Eigen::Ref<Eigen::VectorXd> x) const;
  double cost(const double* x) const;
  void costGradient(const double* x, Eigen::Ref<Eigen::VectorXd> gradient) const;
  void constraintValues(const double* x, Eigen::Ref<Eigen::VectorXd> g) const;
  void jacobianStructure(int* rows, int* cols);
  void jacobianValues(const double* x, double* values);
  /// Every cost has its Hessian: Ipopt can be given ∇²f (with the constraints' curvature left out).
  bool costHessianAvailable() const;
  /// Every cost and every constraint set has its Hessian: Ipopt can be given the Lagrangian's.
  bool lagrangianHessianAvailable() const;
  /// The Hessian Ipopt is given: the costs' alone, or the Lagrangian's (costs and constraints).
  /// Its entries merged (each (row, col) of the lower triangle once).
  void setHessianWithConstraints(bool with_constraints);
  /// Constraint sets, by name, whose curvature the Lagrangian's Hessian leaves out, its entries
  /// too: a quasi-Newton Hessian for rows that are inactive at the solutions of a maneuver (the
  /// drive's support polygon: the CoM sees every coordinate, so its curvature makes each interval's
  /// block dense). A name no set of the problem has is ignored: an optional set that is off
  /// (planner.yaml's names are checked against kConstraintSets when it is read).
  void setHessianWithout(const std::vector<std::string>& names);
  /// Every constraint set's ConstraintSet::setHessianMultiplierFloor: `floor`, or a set's own in
  /// `per_set` (by name; a name no set has is ignored, as in setHessianWithout).
  void setHessianMultiplierFloor(double floor, const std::map<std::string, double>& per_set = {});
  /// Every variable's diagonal entry declared, whether a term has it or not: room for a δ
  /// (addToHessianDiagonal).
  void setHessianDiagonal(bool every);
  /// values (hessianValues's) + δ on the diagonal; needs setHessianDiagonal(true).
  void addToHessianDiagonal(double delta, double* values);
  int hessianNonzeros();
  void hessianStructure(int* rows, int* cols);
  /// factor·∇²f (+ Σ λ_i ∇²g_i with the constraints; `lambda` is then the whole problem's).
  void hessianValues(const double* x, double factor, const double* lambda, double* values);
  /// Largest bound violation of g(x) and of the variable bounds.
  double maxViolation(const double* x) const;
  /// Per-cost values at x, by name (for reports).
  std::vector<std::pair<std::string, double>> costBreakdown(const double* x) const;
  /// Writes the solution back into the sets' values (a warm start for the next solve).
  void setValues(const double* x);

 private:
  void buildStructure();
  std::vector<VariableSet> sets_;
  std::vector<std::unique_ptr<ConstraintSet>> constraints_;
  std::vector<std::unique_ptr<CostTerm>> costs_;
  std::vector<std::vector<Nonzero>> structure_;  // per constraint set, declared once
  std::vector<int> nnz_offset_;
  bool built_ = false;
  void buildHessian();
  std::vector<std::pair<int, int>> hess_entries_;  // merged, sorted
  std::vector<std::vector<int>>
      hess_slot_;  // per cost, then per constraint set: its entries' merged slots
  std::vector<double> hess_scratch_;
  bool hess_built_ = false, hess_constraints_ = false, hess_diagonal_ = false;
  std::vector<int> hess_diagonal_slot_;  // with hess_diagonal_: each variable's entry
  std::vector<std::string> hess_without_;
};

}  // namespace walkex::plan::nlp
