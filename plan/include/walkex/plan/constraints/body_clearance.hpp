// The BodyClearance constraint set (plan/constraints.hpp lists them all); its rows and the equation
// they keep are in the class comment.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"
#include "walkex/plan/sphere_cover.hpp"
#include "walkex/terrain/height_field.hpp"

namespace walkex::plan {

/// Terrain clearance of the body, the cabin and the arm: one row per sample, a smooth minimum over
/// the corners of their collision shapes (CollisionCovers::ground_points) of their height above
/// the map,
///   d_s = m − (1/k) log Σ exp(−k (d_i − m)),  d_i = p_z − h(p_x, p_y),  m = min d_i,
/// k = 1/softness, d_s ≥ d_min. d_s ≤ m; over a planar map a box's lowest point is a corner, so the
/// shapes are d_min above it (vertically: along the normal of a slope θ the gap is cos θ of that).
/// Under a face's middle the map may rise (a bump narrower than the body): the row does not see
/// it, and the controller meets what the map does not tell. Corners over no map cell are left
/// out; none over the map throws.
class BodyClearance : public SampleConstraint {
 public:
  Curvature curvature() const override { return Curvature::kPositionsOnly; }
  BodyClearance(const Grid& grid, PlanKinematics& kin, const terrain::HeightField& map,
                std::vector<BodyPoint> points, double min_clearance, double softness);
  /// d_s at the kinematics' current state (setState), with ∂d_s/∂x when `gradient` is not null.
  double smoothClearance(Eigen::RowVectorXd* gradient) const;

 protected:
  int rowsPerSample() const override { return 1; }
  void rowBounds(const Sample& sample, Eigen::Ref<Eigen::VectorXd> lo,
                 Eigen::Ref<Eigen::VectorXd> hi) const override;
  void evaluateSample(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                      Eigen::Ref<Eigen::VectorXd> g, Eigen::MatrixXd* Gx,
                      Eigen::MatrixXd* Gxd) const override;
  /// ∇²d_s = Σ w_i ∇²d_i − k (Σ w_i ∇d_iᵀ∇d_i − ∇d_sᵀ∇d_s), w_i the softmin's weights; ∇²d_i the
  /// point's curvature along (−∇h, 1) less the map's own (its twist h_xy).
  bool sampleHessian(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                     const Eigen::Ref<const Eigen::VectorXd>& lambda, Eigen::MatrixXd& Hxx,
                     Eigen::MatrixXd& Hxv, Eigen::MatrixXd& Hvv) const override;

 private:
  const terrain::HeightField& map_;
  std::vector<BodyPoint> points_;
  double min_clearance_, k_;
  // At the last evaluation: per point its position in I, ∂p/∂x (with a gradient), gap and
  // weight (0 off the map).
  mutable std::vector<Eigen::Vector3d> p_;
  mutable std::vector<Eigen::Matrix3Xd> J_;
  mutable std::vector<double> d_, w_;
  mutable std::vector<bool> on_map_;
};

}  // namespace walkex::plan
