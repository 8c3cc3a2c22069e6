#include "walkex/plan/costs/wheel_speed_difference.hpp"

#include "cost_detail.hpp"

namespace walkex::plan {

using detail::kX;
using detail::kXd;
using detail::lower;
using detail::pairTerms;
using detail::setOffset;

WheelSpeedDifference::WheelSpeedDifference(const Grid& grid, std::vector<std::array<int, 2>> pairs,
                                           double radius, double weight)
    : CostTerm("wheel_speed_difference"),
      grid_(grid),
      pairs_(std::move(pairs)),
      r_(radius),
      w_(weight) {}

double WheelSpeedDifference::evaluate(const nlp::Variables& v) const {
  const auto x = v.segment(kX), xd = v.segment(kXd);
  const int nx = grid_.nx();
  double f = 0.0;
  for (const Sample& s : grid_.samples()) {
    const double* vec[4] = {x.data() + s.k * nx, xd.data() + s.k * nx, x.data() + (s.k + 1) * nx,
                            xd.data() + (s.k + 1) * nx};
    for (const auto& p : pairs_) {
      double d = 0.0;
      for (int b = 0; b < 4; ++b) d += s.d[b] * (vec[b][p[0]] - vec[b][p[1]]);
      f += w_ * r_ * r_ * d * d;
    }
  }
  return f;
}

void WheelSpeedDifference::addGradient(const nlp::Variables& v,
                                       Eigen::Ref<Eigen::VectorXd> g) const {
  const auto x = v.segment(kX), xd = v.segment(kXd);
  const int nx = grid_.nx();
  for (const Sample& s : grid_.samples()) {
    const double* vec[4] = {x.data() + s.k * nx, xd.data() + s.k * nx, x.data() + (s.k + 1) * nx,
                            xd.data() + (s.k + 1) * nx};
    const int off[4] = {v.offset(kX) + s.k * nx, v.offset(kXd) + s.k * nx,
                        v.offset(kX) + (s.k + 1) * nx, v.offset(kXd) + (s.k + 1) * nx};
    for (const auto& p : pairs_) {
      double d = 0.0;
      for (int b = 0; b < 4; ++b) d += s.d[b] * (vec[b][p[0]] - vec[b][p[1]]);
      for (int b = 0; b < 4; ++b) {
        g[off[b] + p[0]] += 2.0 * w_ * r_ * r_ * d * s.d[b];
        g[off[b] + p[1]] -= 2.0 * w_ * r_ * r_ * d * s.d[b];
      }
    }
  }
}

void WheelSpeedDifference::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                            std::vector<std::pair<int, int>>& e) const {
  const int ox = setOffset(sets, kX), ov = setOffset(sets, kXd);
  int idx[8];
  double coef[8];
  for (const Sample& s : grid_.samples())
    for (const auto& p : pairs_) {
      const int n = pairTerms(s, p, grid_.nx(), ox, ov, idx, coef);
      for (int a = 0; a < n; ++a)
        for (int b = 0; b <= a; ++b) e.push_back(lower(idx[a], idx[b]));
    }
}

void WheelSpeedDifference::hessianValues(const nlp::Variables& v, double* values) const {
  int idx[8], k = 0;
  double coef[8];
  for (const Sample& s : grid_.samples())
    for (const auto& p : pairs_) {
      const int n = pairTerms(s, p, grid_.nx(), v.offset(kX), v.offset(kXd), idx, coef);
      for (int a = 0; a < n; ++a)
        for (int b = 0; b <= a; ++b) values[k++] = 2.0 * w_ * r_ * r_ * coef[a] * coef[b];
    }
}

}  // namespace walkex::plan
