// What the cost terms share: where a variable set starts in the problem's vector, the lower
// triangle's order of an entry, the spline's terms of a wheel pair at a sample.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "walkex/plan/collocation.hpp"

namespace walkex::plan::detail {

constexpr int kX = 0, kXd = 1;  // the planner's first two sets

inline int setOffset(const std::vector<nlp::VariableSet>& sets, int set) {
  int o = 0;
  for (int k = 0; k < set; ++k) o += sets[k].size();
  return o;
}

/// (a, b) ordered into the lower triangle.
inline std::pair<int, int> lower(int a, int b) {
  return a >= b ? std::pair{a, b} : std::pair{b, a};
}

/// The variables a wheel-pair term at sample s touches, with their coefficients in the difference.
inline int pairTerms(const Sample& s, const std::array<int, 2>& p, int nx, int ox, int ov, int* idx,
                     double* coef) {
  const int off[4] = {ox + s.k * nx, ov + s.k * nx, ox + (s.k + 1) * nx, ov + (s.k + 1) * nx};
  int n = 0;
  for (int b = 0; b < 4; ++b) {
    if (s.d[b] == 0.0) continue;  // structural: the sample's kind
    idx[n] = off[b] + p[0], coef[n++] = s.d[b];
    idx[n] = off[b] + p[1], coef[n++] = -s.d[b];
  }
  return n;
}

}  // namespace walkex::plan::detail
