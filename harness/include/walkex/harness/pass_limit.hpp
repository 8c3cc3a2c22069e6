// A scenario's pass limit on one metric (its `pass:` map). Light: the sweep's sample records
// carry them.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "walkex/common/config/field.hpp"

namespace walkex::harness {

/// A pass limit: the metric's largest passing value (`metric: 0.3`, or `{max: 0.3}`), its
/// smallest (`{min: 0.3}`), or both.
struct PassLimit {
  std::optional<double> min, max;
  void fromNumber(double v) { max = v; }
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(min).optional().doc("the smallest value that passes"));
    a(WALKEX_FIELD(max).optional().doc("the largest value that passes"));
  }
  void validate(const config::Validation& v) const {
    v.require(min || max, "", "expected min, max or both");
    v.require(!min || !max || *min <= *max, "min", "expected min ≤ max");
  }
};

/// The scenario's pass limits (metric → the values that pass) against `metrics`: a line in
/// `failures` for each limit not met (a true/false metric counts as 1/0), the limit's name in
/// `unchecked` for a metric the run has not (an est_* limit on a run with --estimator truth).
void applyPassLimits(const std::map<std::string, PassLimit>& pass, const nlohmann::json& metrics,
                     nlohmann::json& failures, nlohmann::json& unchecked);

/// A line in `failures` ("metric base_roll_max_deg is not finite") for every NaN or ±inf number in
/// `metrics`, nested ones named by their path (wheel_sinkage_m.LF): a run with one never passes,
/// limited or not. (run.json would write it as null, which no reader takes for a failure.)
void failNonFiniteMetrics(const nlohmann::json& metrics, nlohmann::json& failures);

}  // namespace walkex::harness
