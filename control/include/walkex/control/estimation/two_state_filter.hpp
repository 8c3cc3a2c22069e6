// The two-state information filter (Bloesch et al., 2017) over the base state of residuals.hpp:
// each step solves, by iterated Gauss–Newton, for the previous and the current state together —
// the previous one's prior (its information from the last step), the IMU propagation between
// them, and the current one's measurements (GNSS antennas, stance-wheel kinematics) — then
// marginalises the previous state (Schur complement) into the current state's information.
// GNSS fixes are gated by their Mahalanobis distance against the predicted covariance.
//
// Part of issue [estimation]: cabin IMU, joint encoders and start-up alignment are not in yet.
#pragma once

#include <vector>

#include "walkex/control/estimation/residuals.hpp"

namespace walkex::control::estimation {

struct FilterNoise {
  double gyro = 2e-3, accelerometer = 0.03;           ///< white noise per sample (σ, at the sample rate)
  double gyro_bias_walk = 1e-5, accel_bias_walk = 1e-4;  ///< σ per √s
  double gnss = 0.02;                                 ///< m, per axis
  double wheel_velocity = 0.05;                       ///< m/s: how well a stance wheel obeys the constraint
  double gnss_gate_chi2 = 16.27;                      ///< χ²(3) at 0.999
  int iterations = 2;
};

class TwoStateFilter {
 public:
  TwoStateFilter(const BaseState& initial, const Eigen::Matrix<double, kErrorDim, kErrorDim>& initial_covariance,
                 FilterNoise noise = {});
  /// One step of dt with the chassis IMU sample, the GNSS antennas that have a fresh fix and the
  /// stance wheels' constraints. Returns the number of GNSS fixes used (gated ones are not).
  int step(const ImuPropagation& imu, const std::vector<GnssPosition>& gnss, const std::vector<WheelKinematics>& wheels);
  const BaseState& state() const { return x_; }
  Eigen::Matrix<double, kErrorDim, kErrorDim> covariance() const;
  int gnssRejected() const { return rejected_; }

 private:
  BaseState x_;
  Eigen::Matrix<double, kErrorDim, kErrorDim> info_;
  FilterNoise n_;
  int rejected_ = 0;
  std::vector<bool> use_;  // per GNSS fix of a step: passed the gate (reused)
};

}  // namespace walkex::control::estimation
