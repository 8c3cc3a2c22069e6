#include "estimator_metrics.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "walkex/model/model.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::harness {

const std::vector<std::string>& EstimatorMetrics::names() {
  static const std::vector<std::string> n = {
      "est_pos_err_rms_m",    "est_roll_pitch_err_rms_deg", "est_yaw_err_rms_deg",
      "est_vel_err_rms_mps",  "est_tick_us_median",         "est_nees_out_of_bounds_ratio",
      "est_nees_mean",        "est_gnss_rejected",          "est_outage_drift_m",
      "est_recovery_jump_m",  "est_recovery_jump_chi2",     "est_outlier_pos_err_m",
      "est_nees_below_ratio", "est_nees_above_ratio",       "est_nees_pos_mean",
      "est_nees_att_mean",    "est_nees_vel_mean"};
  return n;
}

void EstimatorMetrics::add(double t, const interface::EstimatedState& est,
                           const Eigen::VectorXd& true_q, const Eigen::VectorXd& true_u,
                           double tick_us, int gnss_used, int gnss_rejected) {
  gnss_rejected_ += gnss_rejected;
  ticks_.add(tick_us);
  const Eigen::Matrix3d R_true = model::baseQuaternion(true_q).normalized().toRotationMatrix();
  last_.segment<3>(0) = est.position - true_q.head<3>();
  last_.segment<3>(3) = model::rotationLog(R_true.transpose() * est.orientation.toRotationMatrix());
  last_.segment<3>(6) = est.linear_velocity - true_u.head<3>();
  pos_sq_ += last_.segment<3>(0).squaredNorm();
  rp_sq_ += last_.segment<2>(3).squaredNorm();
  yaw_sq_ += last_[5] * last_[5];
  vel_sq_ += last_.segment<3>(6).squaredNorm();
  const Eigen::Matrix<double, 9, 9> P = est.covariance.topLeftCorner<9, 9>();
  last_nees_ = last_.dot(P.ldlt().solve(last_));
  below_ += last_nees_ < kNeesLow;
  above_ += last_nees_ > kNeesHigh;
  for (int b = 0; b < 3; ++b) {
    const Eigen::Vector3d e = last_.segment<3>(3 * b);
    last_block_nees_[b] = e.dot(P.block<3, 3>(3 * b, 3 * b).ldlt().solve(e));
    block_nees_sum_[b] += last_block_nees_[b];
  }
  nees_sum_ += last_nees_;
  ++n_;
  const Eigen::Vector3d e_pos = last_.segment<3>(0);
  if (outage_start_ >= 0 && t >= outage_start_) {
    if (!outage_started_) outage_err0_ = e_pos, outage_started_ = true;
    if (!recovered_) {
      if (t >= outage_end_ && gnss_used > 0 && have_last_) {  // the first fix after the outage
        const Eigen::Vector3d jump = est.position - last_position_;
        recovery_jump_ = jump.norm();
        recovery_chi2_ = jump.dot(last_position_cov_.ldlt().solve(jump));
        recovered_ = true;
      } else {
        outage_drift_ = std::max(outage_drift_, (e_pos - outage_err0_).norm());
      }
    }
  }
  if (outlier_at_ >= 0 && t >= outlier_at_ && t < outlier_at_ + 1.0)
    outlier_err_ = std::max(outlier_err_, e_pos.norm());
  last_position_ = est.position;
  last_position_cov_ = est.covariance.topLeftCorner<3, 3>();
  have_last_ = true;
}

void EstimatorMetrics::finish(nlohmann::json& m) const {
  if (n_ == 0) return;
  constexpr double kDeg = 180.0 / M_PI;
  m["est_pos_err_rms_m"] = std::sqrt(pos_sq_ / n_);
  m["est_roll_pitch_err_rms_deg"] = std::sqrt(rp_sq_ / n_) * kDeg;
  m["est_yaw_err_rms_deg"] = std::sqrt(yaw_sq_ / n_) * kDeg;
  m["est_vel_err_rms_mps"] = std::sqrt(vel_sq_ / n_);
  m["est_nees_out_of_bounds_ratio"] = static_cast<double>(below_ + above_) / n_;
  m["est_nees_below_ratio"] = static_cast<double>(below_) / n_;
  m["est_nees_above_ratio"] = static_cast<double>(above_) / n_;
  m["est_nees_pos_mean"] = block_nees_sum_[0] / n_;
  m["est_nees_att_mean"] = block_nees_sum_[1] / n_;
  m["est_nees_vel_mean"] = block_nees_sum_[2] / n_;
  m["est_nees_mean"] = nees_sum_ / n_;
  m["est_gnss_rejected"] = gnss_rejected_;
  if (outage_start_ >= 0) {
    m["est_outage_drift_m"] = outage_drift_;
    m["est_recovery_jump_m"] = recovery_jump_;
    m["est_recovery_jump_chi2"] = recovery_chi2_;
  }
  if (outlier_at_ >= 0) m["est_outlier_pos_err_m"] = outlier_err_;
  m["est_tick_us_median"] = ticks_.percentile(0.5);
}

}  // namespace walkex::harness
