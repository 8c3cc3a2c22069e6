// The SelfCollision constraint set (plan/constraints.hpp lists them all); its rows and the equation
// they keep are in the class comment.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"
#include "walkex/plan/sphere_cover.hpp"

namespace walkex::plan {

/// Self-collision: the arm's outer links at least `min_distance` from the body and the front legs,
/// as one row per sample — a smooth minimum over the sphere covers of every pair,
///   d_s = m − (1/k) log Σ exp(−k (d_ij − m)),  d_ij = |c_i − c_j| − r_i − r_j,  m = min d_ij,
/// with k = 1/softness. d_s ≤ m ≤ the shapes' distance, so d_s ≥ d_min keeps the URDF's boxes
/// apart by d_min; d_s is smooth, and exceeds m − log(n)/k when n pairs are equally near.
/// The distance between two bodies of one machine does not depend on the base's six coordinates:
/// they are not among the row's columns.
class SelfCollision : public SampleConstraint {
 public:
  Curvature curvature() const override { return Curvature::kPositionsOnly; }
  SelfCollision(const Grid& grid, PlanKinematics& kin, std::vector<SphereCover> covers,
                std::vector<std::pair<int, int>> pairs, double min_distance, double softness);
  ~SelfCollision() override;
  /// d_s at the kinematics' current state (setState), with ∂d_s/∂x when `gradient` is not null.
  double smoothDistance(Eigen::RowVectorXd* gradient) const;

 protected:
  int rowsPerSample() const override { return 1; }
  void rowColumns(int, std::vector<int>& columns) const override { columns = columns_; }
  void rowBounds(const Sample& sample, Eigen::Ref<Eigen::VectorXd> lo,
                 Eigen::Ref<Eigen::VectorXd> hi) const override;
  void evaluateSample(const Sample& sample, const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                      Eigen::Ref<Eigen::VectorXd> g, Eigen::MatrixXd* Gx,
                      Eigen::MatrixXd* Gxd) const override;

 private:
  std::vector<SphereCover> covers_;
  std::vector<std::pair<int, int>> pairs_;
  double min_distance_, k_;
  std::vector<int> columns_;
  // The broad phase's and the gradient's working state (per cover its sphere and cluster
  // centres in I, the near pairs found at recent states): self_collision.cpp's.
  struct Near;
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
  void placeClusterBounds() const;
  double broadPhase(std::vector<Near>& near) const;  // the near pairs at the kinematics' state;
                                                     // their minimum
};

}  // namespace walkex::plan
