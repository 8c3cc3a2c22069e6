// The SupportPolygon constraint set (plan/constraints.hpp lists them all); its rows and the
// equation they keep are in the class comment.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"
#include "walkex/plan/constraints/leg_frames.hpp"

namespace walkex::plan {

/// Static stability: the CoM's ground projection at least `margin` inside every edge of the
/// stance wheels' support polygon (LF → LH → RH → RF, counter-clockwise seen from above).
class SupportPolygon : public SampleConstraint {
 public:
  Curvature curvature() const override { return Curvature::kPositionsOnly; }
  /// The polygon of the legs in stance at each sample (a triangle while one swings, from `guard`
  /// before its lift-off to `guard` after its touch-down: the constraint points are that far
  /// apart, and the CoM must be in the triangle when the wheel leaves the ground).
  SupportPolygon(const Grid& grid, PlanKinematics& kin, const LegFrames& legs, double margin,
                 const Gait& gait = {}, double guard = 0.0);

 protected:
  int rowsPerSample() const override { return 4; }
  void rowBounds(const Sample& sample, Eigen::Ref<Eigen::VectorXd> lo,
                 Eigen::Ref<Eigen::VectorXd> hi) const override;
  void evaluateSample(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                      Eigen::Ref<Eigen::VectorXd> g, Eigen::MatrixXd* Gx,
                      Eigen::MatrixXd* Gxd) const override;

 private:
  const LegFrames& legs_;
  double margin_;
  Gait gait_;
  double guard_;
  int edges(double t, int* order) const;  // the stance legs in LF → LH → RH → RF order
};

}  // namespace walkex::plan
