// The constant-memory percentiles of timing figures against the exact ones: the ⌈p·n⌉-th
// smallest value of the whole series, sorted.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "walkex/harness/duration_histogram.hpp"

namespace walkex::harness {
namespace {

double exactPercentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  const size_t rank = p > 0.0 ? static_cast<size_t>(std::ceil(p * n)) : 1;
  return v[std::min(rank, v.size()) - 1];
}

TEST(DurationHistogram, PercentilesAreWithinHalfAPercentOfTheExactOnesAndTheMaximumIsExact) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> tick(std::log(150e-6), 0.4);  // s, a tick's work
  for (const int n : {1, 2, 17, 1000, 100000}) {
    DurationHistogram h;
    std::vector<double> v;
    for (int i = 0; i < n; ++i) {
      const double x = i % 97 == 0 ? 25e-3 : tick(rng);  // and an occasional late one
      h.add(x);
      v.push_back(x);
    }
    EXPECT_EQ(h.count(), n);
    for (const double p : {0.0, 0.5, 0.9, 0.99, 0.999, 1.0}) {
      const double exact = exactPercentile(v, p);
      EXPECT_NEAR(h.percentile(p), exact, 0.005 * exact + 1e-15) << "n " << n << " p " << p;
    }
    EXPECT_EQ(h.max(), exactPercentile(v, 1.0)) << n;
  }
}

TEST(DurationHistogram, EmptyZeroNegativeAndNaNAreCountedAsNone) {
  DurationHistogram h;
  EXPECT_EQ(h.percentile(0.5), 0.0);
  EXPECT_EQ(h.max(), 0.0);
  h.add(0.0);
  h.add(-1.0);
  h.add(std::nan(""));
  EXPECT_EQ(h.count(), 3);
  EXPECT_EQ(h.percentile(0.99), 0.0);
  h.add(2e6);  // beyond the last bin: still the exact maximum
  EXPECT_EQ(h.max(), 2e6);
  EXPECT_EQ(h.percentile(1.0), 2e6);
}

}  // namespace
}  // namespace walkex::harness
