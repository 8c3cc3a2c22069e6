// The metrics of a closed-loop run, accumulated tick by tick from the twin's truth against the
// reference: attitude, tracking errors, stability margin, wheel slip, timing.
#pragma once

#include <algorithm>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "walkex/harness/duration_histogram.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"
#include "walkex/terrain/height_field.hpp"

namespace walkex::harness {

class RunMetrics {
 public:
  /// `truth`: the terrain the run is on, for slide_m (none: not measured).
  explicit RunMetrics(const model::Model& model, const terrain::HeightField* truth = nullptr);
  /// The body's lowest point over the terrain at this tick (Simulation::bodyClearance).
  void addClearance(double clearance_m) { clearance_min_ = std::min(clearance_min_, clearance_m); }
  /// One control tick: true state (q, u), the reference point, the controller's tick time.
  /// `tracking`: the reference is still under way. The tracking errors (RMS and maxima against
  /// the reference) are taken over those ticks only — a paced plan ends later than the plan's
  /// own clock, and the hold after its end is not part of tracking it; the rest over every tick.
  void add(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const interface::ReferencePoint& ref,
           double dt, double tick_us, bool tracking = true);
  /// All metrics (names as in docs/harness.md); `crashed` from the twin, wall time of the run.
  nlohmann::json finish(bool crashed, double simulated_s, double wall_s) const;
  static const std::vector<std::string>& names();

 private:
  /// Roll or pitch beyond this: tipped over.
  static constexpr double kTippedDeg = 30.0;
  /// A fall line on ground steeper than this grade (|n_xy| ≈ grade): level ground has none.
  static constexpr double kLevel = 1e-3;
  const model::Model& model_;
  const terrain::HeightField* truth_;
  double clearance_min_ = std::numeric_limits<double>::infinity();
  double slide_max_ = 0.0;
  double radius_;
  model::Data data_;
  std::vector<int> wheel_frames_;
  int lf_hfe_;
  int n_ = 0, nt_ = 0;  // ticks, and of them those while the reference was under way
  Eigen::Vector2d start_xy_ = Eigen::Vector2d::Zero();
  double roll_max_ = 0, pitch_max_ = 0, roll_sq_ = 0, pitch_sq_ = 0, roll_err_sq_ = 0,
         pitch_err_sq_ = 0;
  double yaw_err_max_ = 0, across_max_ = 0;
  double attitude_err_max_ = 0, height_err_sq_ = 0, xy_err_sq_ = 0, yaw_err_sq_ = 0,
         wheel_xy_sq_ = 0;
  double drift_max_ = 0, margin_min_ = 1e9, xy_err_final_ = 0;
  double lf_hfe_min_ = 1e9, lf_hfe_max_ = -1e9;
  std::vector<double> lateral_, longitudinal_;
  DurationHistogram ticks_;               // µs; constant memory on a run of any length
  std::vector<Eigen::Vector2d> support_;  // reused every tick
};

}  // namespace walkex::harness
