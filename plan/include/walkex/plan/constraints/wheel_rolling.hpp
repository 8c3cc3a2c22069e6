// The WheelRolling constraint set (plan/constraints.hpp lists them all); its rows and the equation
// they keep are in the class comment.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"
#include "walkex/plan/constraints/leg_frames.hpp"

namespace walkex::plan {

/// Rolling: per stance wheel, no hub velocity along the (horizontal) axle, and the hub's speed
/// along its rolling direction equal to r times the spin rate (2 rows per leg).
class WheelRolling : public SampleConstraint {
 public:
  Curvature curvature() const override { return Curvature::kAffineInRates; }
  /// Only in stance (gait). `side_slip` false: the rows along the axle are free (unbounded), a
  /// diagnosis of what they cost a solve (PlannerConfig::leave_out "side_slip").
  WheelRolling(const Grid& grid, PlanKinematics& kin, const LegFrames& legs, double radius,
               const Gait& gait = {}, bool side_slip = true);

 protected:
  int rowsPerSample() const override { return 8; }
  void rowColumns(int row, std::vector<int>& columns) const override {
    columns = legs_.columns[row / 2];
  }
  void rowBounds(const Sample& sample, Eigen::Ref<Eigen::VectorXd> lo,
                 Eigen::Ref<Eigen::VectorXd> hi) const override;
  void evaluateSample(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                      Eigen::Ref<Eigen::VectorXd> g, Eigen::MatrixXd* Gx,
                      Eigen::MatrixXd* Gxd) const override;
  bool sampleHessian(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                     const Eigen::Ref<const Eigen::VectorXd>& lambda, Eigen::MatrixXd& Hxx,
                     Eigen::MatrixXd& Hxv, Eigen::MatrixXd& Hvv) const override;

 private:
  const LegFrames& legs_;
  double radius_;
  Gait gait_;
  bool side_slip_;
};

}  // namespace walkex::plan
