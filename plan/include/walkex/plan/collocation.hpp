// The transcription: N intervals of fixed length dt, at each node the planner coordinates x_k and
// their rates ẋ_k (variable sets "x" and "xd", node-major), a cubic Hermite spline between nodes.
// The trajectory is C¹ by construction and ẋ is its derivative, so there are no defect
// constraints: the physical constraints are enforced on the spline at every node and at
// interior points of every interval (the midpoint by default), where x(s) and ẋ(s) are fixed
// linear combinations of the two nodes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/nlp/problem.hpp"
#include "walkex/plan/plan_kinematics.hpp"

namespace walkex::plan {

/// A point of the spline: x(s) = Σ c_i v_i, ẋ(s) = Σ d_i v_i over v = (x_k, ẋ_k, x_k+1, ẋ_k+1).
struct Sample {
  int k = 0;  ///< first node
  double t = 0.0;
  double c[4] = {1, 0, 0, 0}, d[4] = {0, 1, 0, 0};
  bool node = true;
};

class Grid {
 public:
  /// `points_per_interval`: the node and that many − 1 interior points (2: node and midpoint).
  Grid(int intervals, double duration, int nx, int points_per_interval = 2);
  int intervals() const { return n_; }
  int nodes() const { return n_ + 1; }
  double dt() const { return dt_; }
  double duration() const { return n_ * dt_; }
  int nx() const { return nx_; }
  /// Nodes and interior points, in time order.
  const std::vector<Sample>& samples() const { return samples_; }
  /// The spline at any t in [0, duration].
  Sample at(double t) const;
  void evaluate(const Sample& s, const Eigen::Ref<const Eigen::VectorXd>& x_all,
                const Eigen::Ref<const Eigen::VectorXd>& xd_all, Eigen::Ref<Eigen::VectorXd> x,
                Eigen::Ref<Eigen::VectorXd> xd) const;

 private:
  int n_, nx_;
  double dt_;
  std::vector<Sample> samples_;
};

/// The contact schedule: per leg (LF, RF, LH, RH) its swing windows (open intervals, s); a leg is
/// in stance outside them. Empty: all four in stance throughout (driving).
struct Gait {
  std::array<std::vector<std::pair<double, double>>, 4> swing;
  /// In swing at t, at least `inset` inside a window.
  bool inSwing(int leg, double t, double inset = 0.0) const {
    for (const auto& [a, b] : swing[leg])
      if (t > a + inset && t < b - inset) return true;
    return false;
  }
  bool stepping() const {
    for (const auto& w : swing)
      if (!w.empty()) return true;
    return false;
  }
};

/// A constraint evaluated at every sample of the grid: the subclass gives g(x(s), ẋ(s)) and its
/// partials; this class applies the spline's chain rule and declares the structure (the dense
/// blocks of the sample's two nodes whose coefficients are not structurally zero).
///
/// Second derivatives: at each sample, the Hessian of λᵀg in the sample's own (x, ẋ) — in closed
/// form where the subclass gives one (sampleHessian), otherwise by forward differences of its
/// exact first derivatives — then mapped onto the two nodes by the spline's coefficients. The
/// differences perturb only the coordinates a row depends on, and the rates only when g is not
/// affine in them (`curvature()`); coordinates no row shares (one leg's joints and another's) are
/// perturbed together, each row's change credited to the one it sees. Samples whose multipliers
/// are all at most the floor (ConstraintSet::setHessianMultiplierFloor) add nothing. Entries are
/// declared for every pair of coordinates that share a row.
class SampleConstraint : public nlp::ConstraintSet {
 public:
  SampleConstraint(std::string name, const Grid& grid, PlanKinematics& kin);
  ~SampleConstraint() override;
  int rows() const override { return rowsPerSample() * static_cast<int>(samples_.size()); }
  void bounds(Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) const override;
  void jacobianStructure(const std::vector<nlp::VariableSet>& sets,
                         std::vector<nlp::Nonzero>& nz) const override;
  void evaluate(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const override;
  void jacobian(const nlp::Variables& v, double* values) const override;
  bool hasHessian() const override { return true; }
  void hessianStructure(const std::vector<nlp::VariableSet>& sets,
                        std::vector<std::pair<int, int>>& entries) const override;
  void hessianValues(const nlp::Variables& v, const double* lambda, double* values) const override;

  /// How g depends on the sample's (x, ẋ) — what its second derivatives need.
  enum class Curvature {
    kLinear,         ///< linear in both: no second derivatives
    kPositionsOnly,  ///< g(x): no ẋ
    kAffineInRates,  ///< g = a(x) + B(x) ẋ: ∂²g/∂ẋ² = 0
    kGeneral,
  };
  virtual Curvature curvature() const { return Curvature::kGeneral; }
  /// The step of the Hessian's forward differences (relative to max(1, |x_i|)): near √ε, where
  /// truncation (~h) and round-off (~ε/h) are about equal.
  static constexpr double kHessianStep = 1e-7;
  /// No rows at the first node: with the start state (x_0, ẋ_0) fixed they are constants, and an
  /// equality's is a zero row of the KKT matrix, which makes it singular. Before the structure
  /// is declared.
  void omitStart();
  /// No rows at the last node: for rows made of the rates alone (g(x, 0) = 0 and ∂g/∂x = 0 there)
  /// when the end is at rest, ẋ_N fixed at 0.
  void omitEnd();
  /// Every sample's Hessian by differences, closed forms or not: their oracle in the tests.
  void setHessianByDifferences(bool on) { by_differences_ = on; }

 protected:
  virtual int rowsPerSample() const = 0;
  /// The coordinates (x indices) row `row` depends on — from the kinematic tree, not from values;
  /// the same for x and ẋ. Default: all of them.
  virtual void rowColumns(int row, std::vector<int>& columns) const;
  virtual void rowBounds(const Sample& sample, Eigen::Ref<Eigen::VectorXd> lower,
                         Eigen::Ref<Eigen::VectorXd> upper) const = 0;
  /// g at the sample's (x, ẋ) (as towr's UpdateConstraintAtInstance(t, k, g): the sample's time
  /// and spline coefficients passed in); when Gx is not null also ∂g/∂x and ∂g/∂ẋ (rows × n_x
  /// each, zeroed by the caller).
  virtual void evaluateSample(const Sample& sample, const Eigen::VectorXd& x,
                              const Eigen::VectorXd& xd, Eigen::Ref<Eigen::VectorXd> g,
                              Eigen::MatrixXd* Gx, Eigen::MatrixXd* Gxd) const = 0;

  /// The sample's ∂²(λᵀg) in closed form, added into Hxx = ∂²/∂x², Hxv(i, j) = ∂²/∂x_i∂ẋ_j and
  /// Hvv = ∂²/∂ẋ² (n_x × n_x, zeroed by the caller; Hxx and Hvv symmetric). Only those that
  /// curvature() says are not zero: Hxv not for kPositionsOnly, Hvv only for kGeneral (the
  /// others are not zeroed per sample). `lambda` holds the sample's multipliers. false (the
  /// default): differences.
  virtual bool sampleHessian(const Sample& /*sample*/, const Eigen::VectorXd& /*x*/,
                             const Eigen::VectorXd& /*xd*/,
                             const Eigen::Ref<const Eigen::VectorXd>& /*lambda*/,
                             Eigen::MatrixXd& /*Hxx*/, Eigen::MatrixXd& /*Hxv*/,
                             Eigen::MatrixXd& /*Hvv*/) const {
    return false;
  }

  /// Rows at the interior samples only (before the structure is declared).
  void interiorOnly();

  const Grid& grid_;
  PlanKinematics& kin_;

 private:
  static constexpr int x_set_ = 0, xd_set_ = 1;  // the planner adds "x", then "xd"
  bool by_differences_ = false;
  std::vector<Sample>
      samples_;  // where the rows are: every sample of the grid unless interiorOnly()
  // What the structure declarations work out once (per row its columns; the Hessian's entries,
  // coordinate groups and runs) and the differences' matrices: collocation.cpp's.
  struct Layout;
  std::unique_ptr<Layout> layout_;
  bool blockInHessian(const Sample& s, int block) const;
  // The sample's Hessian by forward differences of evaluateSample's first derivatives.
  void differenced(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                   const Eigen::Ref<const Eigen::VectorXd>& lambda, Eigen::MatrixXd& Hxx,
                   Eigen::MatrixXd& Hxv, Eigen::MatrixXd& Hvv) const;
  void groupHessianColumns(const std::vector<std::vector<int>>& row_columns) const;
  template <class F>
  void forEachHessianEntry(const Sample& s, F&& f) const;
};

}  // namespace walkex::plan
