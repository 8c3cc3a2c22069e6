// The BaseClearance constraint set (plan/constraints.hpp lists them all); its rows and the equation
// they keep are in the class comment.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"
#include "walkex/terrain/height_field.hpp"

namespace walkex::plan {

/// Body clearance: the base's origin at least `min_height` above the map under it,
/// z − h(x, y) ≥ min_height (1 row). The map knows nothing of the soil: a body planned low sinks
/// with the wheels and touches the mud (docs/plan-decisions.md).
class BaseClearance : public SampleConstraint {
 public:
  Curvature curvature() const override { return Curvature::kPositionsOnly; }
  BaseClearance(const Grid& grid, PlanKinematics& kin, const terrain::HeightField& map,
                double min_height);

 protected:
  int rowsPerSample() const override { return 1; }
  void rowColumns(int, std::vector<int>& columns) const override { columns = {0, 1, 2}; }
  void rowBounds(const Sample& sample, Eigen::Ref<Eigen::VectorXd> lo,
                 Eigen::Ref<Eigen::VectorXd> hi) const override;
  void evaluateSample(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                      Eigen::Ref<Eigen::VectorXd> g, Eigen::MatrixXd* Gx,
                      Eigen::MatrixXd* Gxd) const override;

 private:
  const terrain::HeightField& map_;
  double min_height_;
};

}  // namespace walkex::plan
