// Whole-body references: what the planner (or a scripted motion) asks the controller to do,
// time-indexed at the control rate, with the contact schedule.
//
// One ReferencePoint holds the full configuration and velocity (base pose and twist, every joint
// position and velocity, in the model's q / u layout), the wheel contact points and the shovel
// frame that follow from them, and per leg whether its wheel is in stance. A Reference is a
// sequence of points at a fixed period; sample(t) interpolates (linearly; the base orientation by
// slerp) and holds the ends. The planner and the scripted generator both produce this type.
//
// Its time may reach beyond its last point: held there until a later end (a stand, or a drive
// that has stopped), or repeating with a period (a posture sine). So a reference's memory is
// that of its motion, not of the run's duration (≈ 850 B per sampled point with the M545 model).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "walkex/model/model.hpp"

namespace walkex::interface {

/// The model's legs (model.hpp): LF, RF, LH, RH, in that order everywhere.
using model::kLegNames;
using model::kLegs;

struct ReferencePoint {
  double t = 0.0;       ///< the controller's clock time this point is for
  double plan_t = 0.0;  ///< the reference's own time it was sampled at (= t unless paced)
  /// The reference clock's rate (1: the plan's own; ReferenceClock): the rates below are already
  /// scaled by it, so u / pace is the plan's own speed.
  double pace = 1.0;
  Eigen::VectorXd q;  ///< n_q: base position, quaternion (x y z w), joints
  Eigen::VectorXd u;  ///< n_u: base velocity (I), angular velocity (B), joint velocities
  std::array<Eigen::Vector3d, kLegs> wheel_position{};        ///< contact point under each wheel, I
  std::array<Eigen::Vector3d, kLegs> wheel_velocity{};        ///< of that point, I
  Eigen::Vector3d shovel_position = Eigen::Vector3d::Zero();  ///< SHOVEL frame origin, I
  Eigen::Quaterniond shovel_orientation = Eigen::Quaterniond::Identity();
  Eigen::Matrix<double, 6, 1> shovel_twist = Eigen::Matrix<double, 6, 1>::Zero();  ///< [v; ω] in I
  std::array<bool, kLegs> stance{true, true, true, true};
  /// The reference it is from keeps every wheel on the ground throughout: a drive, tracked on
  /// its wheels (a tracking lag allowed, slip steered out); one that steps is timed limb by limb.
  bool drive = false;

  explicit ReferencePoint(const model::Model& model = model::Model());
};

class Reference {
 public:
  Reference() = default;
  /// Points at t0, t0 + dt, … (their t fields are set from the index).
  Reference(double t0, double dt, std::vector<ReferencePoint> points);
  /// The same, lasting until t0 + dt · end_index (≥ the last point's index; −1: the last
  /// point's). After the last
  /// point it is held, or with period > 0 it repeats (point k + period is point k: the points
  /// must cover at least one period and one sample, period + 1 of them).
  Reference(double t0, double dt, std::vector<ReferencePoint> points, long end_index,
            long period = 0);

  double startTime() const { return t0_; }
  double endTime() const { return t0_ + dt_ * static_cast<double>(end_index_); }
  double period() const { return dt_; }
  /// t has reached the end (within round-off of a clock summed tick by tick).
  bool ended(double t) const { return t >= endTime() - 1e-6; }
  /// The stored points (a held or repeating reference stores fewer than its grid has).
  const std::vector<ReferencePoint>& points() const { return points_; }
  /// Samples on its grid, held and repeated ones included.
  long sampleCount() const { return points_.empty() ? 0 : end_index_ + 1; }
  /// Sample k of the grid (0 ≤ k < sampleCount()): a stored point, the held last one, or the
  /// same phase of the first period. Its `t` is the stored point's; the grid's is
  /// startTime() + period() · k.
  const ReferencePoint& sampleAt(long k) const;
  bool empty() const { return points_.empty(); }
  /// Every point keeps all four wheels in stance (ReferencePoint::drive).
  bool drive() const { return drive_; }

  /// Interpolated point at t (held before the start and after the end). `out` must be sized
  /// for the model (ReferencePoint(model)); nothing is allocated.
  void sample(double t, ReferencePoint& out) const;

 private:
  double t0_ = 0.0, dt_ = 0.01;
  long end_index_ = 0;  ///< the last sample's index, sampled or not
  long period_ = 0;     ///< 0: held after the last point
  bool drive_ = false;
  std::vector<ReferencePoint> points_;
};

}  // namespace walkex::interface
