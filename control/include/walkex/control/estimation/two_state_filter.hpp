// The two-state information filter (Bloesch et al., 2017) over the base state of residuals.hpp:
// each step solves, by iterated Gauss–Newton, for the previous and the current state together —
// the previous one's prior (its information from the last step), the IMU propagation between
// them, and the current one's measurements (GNSS antennas, stance-wheel kinematics, the cabin
// gyro) — then marginalises the previous state (Schur complement) into the current state's
// information.
//
// Outliers are gated against the predicted covariance (prior + IMU, marginalised) before the
// update: a GNSS fix by its Mahalanobis distance (3 dof), a stance wheel's lateral and normal rows
// each on its own (1 dof) — a wheel climbing an unmapped bump is not "not moving along the
// normal", and its normal row goes while its lateral row stays. A filter that has drifted beyond
// its own covariance would reject every fix from then on; after gnss_lockout_s of that its
// position and velocity information is released instead (docs/estimation.md).
#pragma once

#include <limits>
#include <vector>

#include "walkex/control/estimation/residuals.hpp"

namespace walkex::control::estimation {

struct FilterNoise {
  double gyro = 2e-3,
         accelerometer = 0.03;  ///< chassis IMU white noise per sample (σ, at the sample rate)
  double cabin_gyro = 2e-3;     ///< cabin IMU gyro, per sample
  double turn_rate = 2e-3;      ///< TURN encoder velocity, σ
  double gyro_bias_walk = 1e-5,
         accel_bias_walk = 1e-4;  ///< σ per √s (the cabin gyro's as the chassis one's)
  double gnss = 0.02;             ///< m, per axis
  double wheel_lateral = 0.05,
         wheel_normal = 0.05;  ///< m/s: how well a stance wheel obeys its constraint, each step
  /// The ground slip (residuals.hpp): σ of its stationary spread (m/s) and its correlation time
  /// (s). The wheels' sideways error that lasts, where wheel_lateral is the one that does not.
  double ground_slip = 0.3, ground_slip_time_s = 2.0;
  /// s: without a fix for this long the slip is held where it is, and the wheels' rows take the
  /// ground's own slip of 0. Only the fixes tell a sliding machine from an IMU that drifts;
  /// without them the rows would go to the slip, not to the velocity, and dead reckoning on firm
  /// ground would lose them. Infinite: never held.
  double ground_slip_fix_gap_s = std::numeric_limits<double>::infinity();
  double gnss_gate_chi2 = 16.27;   ///< χ²(3) at 0.999
  double wheel_gate_chi2 = 10.83;  ///< χ²(1) at 0.999, per row
  /// s: no GNSS fix passing the gate for this long, and the latest failing it too, means the
  /// filter, not two antennas, is wrong: its position and velocity information is released
  /// (their covariance made 1e6 times larger), so that the next fixes pass. Infinite: never.
  double gnss_lockout_s = std::numeric_limits<double>::infinity();
  int iterations = 2;
};

/// What one step used and rejected.
struct StepReport {
  int gnss_used = 0, gnss_rejected = 0;
  int wheel_rows_used = 0, wheel_rows_rejected = 0;
};

class TwoStateFilter {
 public:
  using Covariance = Eigen::Matrix<double, kErrorDim, kErrorDim>;
  TwoStateFilter(const BaseState& initial, const Covariance& initial_covariance,
                 FilterNoise noise = {});
  /// One step of dt with the chassis IMU sample, the GNSS antennas that have a fresh fix, the
  /// stance wheels' constraints and (when not null) the cabin gyro. Allocates nothing once its
  /// per-step buffers have grown to the largest number of fixes and wheels seen.
  StepReport step(const ImuPropagation& imu, const std::vector<GnssPosition>& gnss,
                  const std::vector<WheelKinematics>& wheels, const CabinGyro* cabin = nullptr);
  const BaseState& state() const { return x_; }
  Covariance covariance() const;
  const FilterNoise& noise() const { return n_; }
  int gnssRejected() const { return rejected_gnss_; }
  int wheelRowsRejected() const { return rejected_wheel_rows_; }
  /// How often a GNSS lock-out released the position and velocity information.
  int gnssReleases() const { return releases_; }

 private:
  BaseState x_;
  Covariance info_;
  FilterNoise n_;
  int rejected_gnss_ = 0, rejected_wheel_rows_ = 0;
  double since_fix_s_ = 0.0;  // since the last step with a fix (the slip is held beyond the gap)
  bool rejecting_ = false;    // a fix failed the gate and none has passed it since
  double rejected_since_s_ = 0.0;  // since that first failed fix
  bool locked_out_ = false;        // release before the next gating
  int releases_ = 0;
  std::vector<char> use_gnss_, use_wheel_;  // per step: which fixes and wheel rows passed the gate
};

}  // namespace walkex::control::estimation
