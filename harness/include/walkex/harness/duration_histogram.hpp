// Percentiles of a timing series in constant memory, for runs of any length: logarithmic bins
// 0.5 % wide from 1e-9 to 1e6 (of the caller's unit), so a percentile comes out within 0.5 %
// of the exact one (the upper edge of its bin, clamped to the smallest and largest value); the
// maximum is exact. Adding never allocates. Percentiles follow output.hpp's percentile(): the
// ⌈p·n⌉-th smallest value.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace walkex::harness {

class DurationHistogram {
 public:
  void add(double v) {
    if (!(v >= 0.0)) v = 0.0;  // a negative or NaN timing counts as none
    ++bins_[bin(v)];
    ++count_;
    max_ = std::max(max_, v);
    min_ = std::min(min_, v);
  }
  long count() const { return count_; }
  double max() const { return count_ > 0 ? max_ : 0.0; }

  /// 0 when empty.
  double percentile(double p) const {
    if (count_ == 0) return 0.0;
    if (p >= 1.0) return max_;
    const long rank = std::clamp<long>(
        p > 0.0 ? static_cast<long>(std::ceil(p * static_cast<double>(count_))) : 1, 1, count_);
    long seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= rank) return std::clamp(upperEdge(i), min_, max_);
    }
    return max_;
  }

 private:
  static constexpr double kLowest = 1e-9, kRatio = 1.005;
  // ln(1e6 / 1e-9) / ln(1.005) ≈ 6 925, plus the bin at or below kLowest.
  static constexpr int kBins = 6928;

  static int bin(double v) {
    if (v <= kLowest) return 0;
    const double i = std::ceil(std::log(v / kLowest) / std::log(kRatio));
    return static_cast<int>(std::min(i, static_cast<double>(kBins - 1)));
  }
  static double upperEdge(int i) { return kLowest * std::pow(kRatio, i); }

  std::array<std::int64_t, kBins> bins_{};
  long count_ = 0;
  double max_ = 0.0, min_ = std::numeric_limits<double>::infinity();
};

}  // namespace walkex::harness
