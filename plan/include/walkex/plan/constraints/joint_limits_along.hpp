// The JointLimitsAlong constraint set (plan/constraints.hpp lists them all); its rows and the
// equation they keep are in the class comment.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/model/model.hpp"
#include "walkex/plan/collocation.hpp"

namespace walkex::plan {

/// A joint's planned range: inside its limits by `margin`, but never so far as to leave out its
/// nominal posture (the telescope rests fully retracted, on its lower limit): lower =
/// min(limit + margin, nominal), upper = max(limit − margin, nominal).
std::pair<double, double> plannedJointRange(const model::Joint& joint, double margin,
                                            double nominal);

/// Joint position limits along the spline (the variable bounds hold them at the nodes only; the
/// cubic can overshoot between them).
class JointLimitsAlong : public SampleConstraint {
 public:
  Curvature curvature() const override { return Curvature::kLinear; }
  /// Inside plannedJointRange everywhere but at the start (where the machine stands as it
  /// stands: a joint resting on its limit is moved off it over the first interval). `at_nodes`
  /// false: rows between the nodes only. At the nodes they repeat the variable bounds, and two
  /// identical constraints active at once (the crab's steering on its limits) are degenerate for
  /// the interior-point method (docs/plan-decisions.md "Joint-limit rows between the nodes only").
  JointLimitsAlong(const Grid& grid, PlanKinematics& kin, double margin,
                   const Eigen::VectorXd& x_start, bool at_nodes = true);

 protected:
  int rowsPerSample() const override { return static_cast<int>(index_.size()); }
  void rowColumns(int row, std::vector<int>& columns) const override {
    columns.assign(1, index_[row]);
  }
  void rowBounds(const Sample& sample, Eigen::Ref<Eigen::VectorXd> lo,
                 Eigen::Ref<Eigen::VectorXd> hi) const override;
  void evaluateSample(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                      Eigen::Ref<Eigen::VectorXd> g, Eigen::MatrixXd* Gx,
                      Eigen::MatrixXd* Gxd) const override;

 private:
  std::vector<int> index_;
  std::vector<double> lower_, upper_, start_;
};

}  // namespace walkex::plan
