// The twin-provided base state, until the state estimator lands (issue [estimation]): the twin's
// true base pose and twist (Measurement::true_q / true_u), delayed by a fixed number of ticks and
// with seeded white noise. It is what it is — a stand-in that lets the controller be tested on
// the twin with realistic imperfection; the field has no truth channel.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "walkex/interface/estimated_state.hpp"
#include "walkex/interface/robot_interface.hpp"

namespace walkex::control {

struct TruthEstimatorOptions {
  int delay_ticks = 1;                    ///< at the control rate
  double position_noise = 0.005;          ///< m, σ (an RTK-grade estimate)
  double orientation_noise = 0.001;       ///< rad, σ (≈ 0.06°)
  double linear_velocity_noise = 0.01;    ///< m/s, σ
  double angular_velocity_noise = 0.002;  ///< rad/s, σ
  std::uint64_t seed = 1;
};

class TruthEstimator {
 public:
  explicit TruthEstimator(TruthEstimatorOptions options = {});
  /// From the measurement's truth channel; throws if it is empty (real hardware).
  const interface::EstimatedState& update(const interface::Measurement& m);
  void reset();

 private:
  TruthEstimatorOptions o_;
  std::vector<interface::EstimatedState> ring_;
  size_t head_ = 0, filled_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  interface::EstimatedState out_;
};

}  // namespace walkex::control
