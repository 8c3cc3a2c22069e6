// `walkex sweep compare BASE NEW`: did tonight's sweep get worse than last night's? Per scenario
// family, the pass-rate change with Fisher's exact test; per metric, the shift of its distribution
// with the Mann–Whitney U test. A regression is a change for the worse with p < 0.01: a lower
// pass rate, or a larger value of a metric the scenario limits (its pass limits are upper
// bounds). Distributions from Boost.Math.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace walkex::harness::sweep {

/// Two-sided p of Fisher's exact test on [[a, b], [c, d]] (rows: base and new; columns: passed
/// and failed): the probability, under equal rates, of a table as unlikely as this one.
double fisherExactTwoSided(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d);

struct MannWhitney {
  double u = 0.0;  ///< U of the first sample
  double z = 0.0;  ///< > 0: the second sample tends larger
  double p = 1.0;  ///< two-sided, normal approximation with tie and continuity corrections
};
MannWhitney mannWhitney(const std::vector<double>& first, const std::vector<double>& second);

/// Compares two sweep folders (or sweep.json files); writes `json_out` and prints a table.
/// Returns 1 when something regressed, 0 otherwise.
int compareSweeps(const std::string& base, const std::string& next, const std::string& json_out,
                  double alpha, std::ostream& os);

}  // namespace walkex::harness::sweep
