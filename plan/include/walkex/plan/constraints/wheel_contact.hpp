// The WheelContact constraint set (plan/constraints.hpp lists them all); its rows and the equation
// they keep are in the class comment.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"
#include "walkex/plan/constraints/leg_frames.hpp"
#include "walkex/terrain/height_field.hpp"

namespace walkex::plan {

/// Each stance wheel's contact point on the map: z_hub − r − h(x_hub, y_hub) = offset (1 row per
/// leg; the offset is what the wheel starts with: tyre deflection and sinkage the map has not).
/// This and the next two give their second derivatives in closed form (PlanKinematics's), which
/// the planner's drive spent a third of its time differencing (docs/plan-decisions.md).
class WheelContact : public SampleConstraint {
 public:
  Curvature curvature() const override { return Curvature::kPositionsOnly; }
  /// In swing (gait) the wheel is off the ground, and `clearance` above it once `inset` into the
  /// swing.
  WheelContact(const Grid& grid, PlanKinematics& kin, const LegFrames& legs,
               const terrain::HeightField& map, double radius, std::array<double, 4> offset,
               const Gait& gait = {}, double clearance = 0.0, double inset = 0.0);

 protected:
  int rowsPerSample() const override { return 4; }
  void rowColumns(int row, std::vector<int>& columns) const override {
    columns = legs_.columns[row];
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
  const terrain::HeightField& map_;
  double radius_;
  std::array<double, 4> offset_;
  Gait gait_;
  double clearance_, inset_;
};

}  // namespace walkex::plan
