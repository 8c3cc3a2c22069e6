// The planner's physical constraints, one class per idea, each evaluated on the spline at every
// node and midpoint (SampleConstraint): stance wheels on the map, rolling without side slip with
// the wheel spinning at the rolling speed, the CoM inside the support polygon shrunk by a
// margin, the body clear of the ground, the shovel's speed limit, the arm kept off the body and
// the front legs. Limits on
// joints, rates, base roll and angular rate are variable bounds (planner.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "walkex/plan/collocation.hpp"
#include "walkex/plan/sphere_cover.hpp"
#include "walkex/terrain/height_field.hpp"

namespace walkex::plan {

/// The legs' bodies and frames the constraints need (LF, RF, LH, RH).
struct LegFrames {
  std::array<int, 4> hub_body{}, wheel_body{}, wheel_index{};  ///< wheel_index: the spin's x index
  std::array<Eigen::Vector3d, 4> hub_offset{};                 ///< hub point in its body
  std::array<Eigen::Vector3d, 4> wheel_axis{};                 ///< spin axis in the wheel body
  std::array<std::vector<int>, 4>
      columns;  ///< the coordinates a leg's wheel depends on: base and its leg
  explicit LegFrames(const model::Model& model);
};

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

/// Joint position limits along the spline (the variable bounds hold them at the nodes only; the
/// cubic can overshoot between them).
class JointLimitsAlong : public SampleConstraint {
 public:
  Curvature curvature() const override { return Curvature::kLinear; }
  /// Inside the limits by `margin` everywhere but at the start (where the machine stands as it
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
