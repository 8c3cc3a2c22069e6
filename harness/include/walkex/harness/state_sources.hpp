// The two places a closed loop's base state comes from (closed_loop.hpp).
//   TwinStateSource: `walkex run` on the twin. The twin-provided state (delayed, noisy truth)
//     always runs, so its noise stream is the same whichever estimator acts; with the two-state
//     filter on, the filter's estimate is used as soon as it has aligned.
//   FilterStateSource: `walkex field` on the machine. The filter alone; its state is unusable when
//     invalid, not finite, or more uncertain than the configured position σ.
#pragma once

#include "walkex/control/estimation/truth_estimator.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
#include "walkex/harness/closed_loop.hpp"

namespace walkex::harness {

class TwinStateSource final : public StateSource {
 public:
  /// `filter`: the two-state filter, or nullptr for the twin-provided state alone.
  TwinStateSource(control::TruthEstimator& truth, control::TsifEstimator* filter)
      : truth_(truth), filter_(filter) {}
  const interface::EstimatedState& update(const interface::Measurement& m,
                                          const std::array<bool, interface::kLegs>& stance,
                                          double t) override;
  bool usable() const override { return true; }
  double lastUs() const override { return us_; }
  /// The last update's state came from the filter (it had aligned).
  bool filtered() const { return filtered_; }

 private:
  control::TruthEstimator& truth_;
  control::TsifEstimator* filter_;
  double us_ = 0.0;
  bool filtered_ = false;
};

class FilterStateSource final : public StateSource {
 public:
  FilterStateSource(control::TsifEstimator& filter, double max_position_sigma_m)
      : filter_(filter), max_sigma_(max_position_sigma_m) {}
  const interface::EstimatedState& update(const interface::Measurement& m,
                                          const std::array<bool, interface::kLegs>& stance,
                                          double t) override;
  bool usable() const override { return usable_; }
  double lastUs() const override { return us_; }
  /// The largest position σ of the last state, m.
  double positionSigma() const { return sigma_; }

 private:
  control::TsifEstimator& filter_;
  double max_sigma_;
  double us_ = 0.0, sigma_ = 0.0;
  bool usable_ = false;
};

/// The largest position standard deviation of a state, m.
double positionSigma(const interface::EstimatedState& est);

}  // namespace walkex::harness
