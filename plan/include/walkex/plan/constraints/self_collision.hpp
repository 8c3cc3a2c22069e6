// The SelfCollision constraint set (plan/constraints.hpp lists them all); its rows and the equation they
// keep are in the class comment.
#pragma once

#include <cstdint>
#include <array>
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
  // Scratch, sized once: per cover its sphere and cluster centres in I; the pairs near enough.
  mutable std::vector<std::vector<Eigen::Vector3d>> world_, clusters_;
  mutable std::vector<std::vector<char>>
      placed_;  // per cover and cluster: its spheres in world_ yet
  struct Near {
    int a, i, b, j;
    double d;
  };
  mutable Near seed_{-1, -1, -1, -1, 0.0};  // the nearest pair at the last broad phase
  // The near pairs found at recent states, by their hash: Ipopt asks for a row's gradient at the
  // point whose values it asked for last, and the broad phase was most of a gradient's cost.
  struct Found {
    Eigen::VectorXd x;
    double m = 0.0, sum = 0.0;
    std::vector<Near> near;
    std::vector<double> weight;  // per near pair, e^(−k (d − m)); sum: theirs
  };
  mutable std::vector<Found> found_;
  mutable std::unordered_multimap<std::uint64_t, int> found_by_hash_;
  mutable int found_used_ = 0;
  double broadPhase(
      std::vector<Near>& near) const;  // the near pairs at the kinematics' state; their minimum
  mutable std::vector<Eigen::Matrix<double, 6, 1>> wrench_;  // per body: Σ w u, Σ w (c − o) × u
  mutable Eigen::Matrix3Xd Jv_, Jw_;
};

}  // namespace walkex::plan
