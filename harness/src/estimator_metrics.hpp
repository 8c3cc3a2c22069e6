// How good the state estimate is against the twin's truth, tick by tick: errors (for log.csv),
// their RMS, and the consistency of the estimate's covariance (NEES of position, attitude and
// velocity against the χ²(9) interval) — the est_* metrics of run.json.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "walkex/harness/duration_histogram.hpp"
#include "walkex/interface/estimated_state.hpp"

namespace walkex::harness {

class EstimatorMetrics {
 public:
  /// Error state of one tick: position (I), attitude Log(R_trueᵀ R_est) (B), velocity (I).
  using Error = Eigen::Matrix<double, 9, 1>;
  /// One tick at time t: the estimate, the true base q (7, quaternion x y z w) and u (6), the
  /// estimator's time, how many GNSS fixes it used and rejected in this tick.
  void add(double t, const interface::EstimatedState& est, const Eigen::VectorXd& true_q,
           const Eigen::VectorXd& true_u, double tick_us, int gnss_used, int gnss_rejected);
  /// A GNSS outage over [start, start + duration): est_outage_drift_m (the largest change of the
  /// position error in it) and, at the first fix after it, est_recovery_jump_m and
  /// est_recovery_jump_chi2 (the jump's Mahalanobis distance against the covariance before it).
  void setOutage(double start, double duration) {
    outage_start_ = start, outage_end_ = start + duration;
  }
  /// An outlier fix at t: est_outlier_pos_err_m, the largest position error in the second after it.
  void setOutlier(double t) { outlier_at_ = t; }
  /// A tick the estimator did not produce a valid state in (still aligning): only its time counts.
  void addTime(double tick_us) { ticks_.add(tick_us); }
  const Error& last() const { return last_; }
  double lastNees() const { return last_nees_; }
  /// The last sample's NEES of one block (0 position, 1 attitude, 2 velocity; χ²(3) each).
  double lastBlockNees(int block) const { return last_block_nees_[block]; }
  /// est_pos_err_rms_m, est_roll_pitch_err_rms_deg, est_yaw_err_rms_deg, est_vel_err_rms_mps,
  /// est_tick_us_median, est_nees_out_of_bounds_ratio (and its two tails), the NEES mean (and per
  /// block: position, attitude, velocity, expectation 3 each) into `metrics`.
  void finish(nlohmann::json& metrics) const;
  static const std::vector<std::string>& names();
  /// The two-sided 95 % interval of χ²(9).
  static constexpr double kNeesLow = 2.700, kNeesHigh = 19.023;

 private:
  Error last_ = Error::Zero();
  double last_nees_ = 0.0;
  double last_block_nees_[3] = {0, 0, 0};
  double pos_sq_ = 0, rp_sq_ = 0, yaw_sq_ = 0, vel_sq_ = 0;
  double outage_start_ = -1, outage_end_ = -1, outlier_at_ = -1;
  Eigen::Vector3d outage_err0_ = Eigen::Vector3d::Zero(), last_position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d last_position_cov_ = Eigen::Matrix3d::Identity();
  bool outage_started_ = false, recovered_ = false, have_last_ = false;
  double outage_drift_ = 0, recovery_jump_ = -1, recovery_chi2_ = -1, outlier_err_ = -1;
  int gnss_rejected_ = 0;
  int n_ = 0, below_ = 0, above_ = 0;
  double nees_sum_ = 0;
  double block_nees_sum_[3] = {0, 0, 0};  // position, attitude, velocity: χ²(3) each
  DurationHistogram ticks_;               // µs; constant memory on a run of any length
};

}  // namespace walkex::harness
