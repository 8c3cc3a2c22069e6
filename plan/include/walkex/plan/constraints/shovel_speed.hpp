// The ShovelSpeed constraint set (plan/constraints.hpp lists them all); its rows and the equation
// they keep are in the class comment.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"

namespace walkex::plan {

/// End-effector speed (eq. 3): |v_SHOVEL|² ≤ v_max².
class ShovelSpeed : public SampleConstraint {
 public:
  Curvature curvature() const override { return Curvature::kGeneral; }
  ShovelSpeed(const Grid& grid, PlanKinematics& kin, double v_max);

 protected:
  int rowsPerSample() const override { return 1; }
  void rowColumns(int, std::vector<int>& columns) const override { columns = columns_; }
  void rowBounds(const Sample& sample, Eigen::Ref<Eigen::VectorXd> lo,
                 Eigen::Ref<Eigen::VectorXd> hi) const override;
  void evaluateSample(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                      Eigen::Ref<Eigen::VectorXd> g, Eigen::MatrixXd* Gx,
                      Eigen::MatrixXd* Gxd) const override;
  bool sampleHessian(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                     const Eigen::Ref<const Eigen::VectorXd>& lambda, Eigen::MatrixXd& Hxx,
                     Eigen::MatrixXd& Hxv, Eigen::MatrixXd& Hvv) const override;

 private:
  int body_;
  Eigen::Vector3d offset_;
  double v_max_;
  std::vector<int> columns_;
};

}  // namespace walkex::plan
