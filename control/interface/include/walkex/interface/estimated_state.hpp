// The base state the controller consumes every tick: pose and twist with their covariance and
// health flags. Produced by the state estimator (issue [estimation]); until it lands, by the
// twin-provided estimate (control/estimation/truth_estimator.hpp: the twin's true base state,
// delayed like the sensors and with noise added).
#pragma once

#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace walkex::interface {

struct EstimatedState {
  double stamp = 0.0;                                               ///< s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               ///< base origin in I, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< base in I
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< base origin, in I, m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< ω_IB in B, rad/s
  Eigen::Matrix<double, 12, 12> covariance =
      Eigen::Matrix<double, 12, 12>::Identity();  ///< [r, φ, v, ω]
  /// How fast the stance wheels slide sideways together over the ground, in I's x-y, m/s (the
  /// estimator's ground slip; NaN from an estimator that does not estimate it).
  Eigen::Vector2d ground_slip = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool valid = false;
};

}  // namespace walkex::interface
