#include "walkex/plan/costs/smoothness.hpp"

#include "cost_detail.hpp"

namespace walkex::plan {

using detail::kX;
using detail::kXd;
using detail::lower;
using detail::setOffset;

Smoothness::Smoothness(const Grid& grid, Eigen::VectorXd weights)
    : CostTerm("smoothness"), grid_(grid), w_(std::move(weights)) {}

double Smoothness::evaluate(const nlp::Variables& v) const {
  const auto x = v.segment(kX), xd = v.segment(kXd);
  const int nx = grid_.nx();
  const double h = grid_.dt();
  double f = 0.0;
  for (int k = 0; k < grid_.intervals(); ++k) {
    const Eigen::ArrayXd d = x.segment((k + 1) * nx, nx) - x.segment(k * nx, nx);
    const Eigen::ArrayXd v0 = xd.segment(k * nx, nx), v1 = xd.segment((k + 1) * nx, nx);
    const Eigen::ArrayXd e = 12.0 * d.square() / (h * h * h) - 12.0 * d * (v0 + v1) / (h * h) +
                             4.0 * (v0 * v0 + v0 * v1 + v1 * v1) / h;
    f += (w_.array() * e).sum();
  }
  return f;
}

void Smoothness::addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const auto x = v.segment(kX), xd = v.segment(kXd);
  const int nx = grid_.nx(), ox = v.offset(kX), ov = v.offset(kXd);
  const double h = grid_.dt();
  for (int k = 0; k < grid_.intervals(); ++k) {
    const Eigen::ArrayXd d = x.segment((k + 1) * nx, nx) - x.segment(k * nx, nx);
    const Eigen::ArrayXd v0 = xd.segment(k * nx, nx), v1 = xd.segment((k + 1) * nx, nx);
    const Eigen::ArrayXd w = w_.array();
    const Eigen::ArrayXd gd = w * (24.0 * d / (h * h * h) - 12.0 * (v0 + v1) / (h * h));
    g.segment(ox + (k + 1) * nx, nx) += gd.matrix();
    g.segment(ox + k * nx, nx) -= gd.matrix();
    g.segment(ov + k * nx, nx) += (w * (-12.0 * d / (h * h) + 4.0 * (2.0 * v0 + v1) / h)).matrix();
    g.segment(ov + (k + 1) * nx, nx) +=
        (w * (-12.0 * d / (h * h) + 4.0 * (v0 + 2.0 * v1) / h)).matrix();
  }
}

void Smoothness::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                  std::vector<std::pair<int, int>>& e) const {
  const int ox = setOffset(sets, kX), ov = setOffset(sets, kXd), nx = grid_.nx();
  for (int k = 0; k < grid_.intervals(); ++k)
    for (int i = 0; i < nx; ++i) {
      const int v[4] = {ox + k * nx + i, ox + (k + 1) * nx + i, ov + k * nx + i,
                        ov + (k + 1) * nx + i};
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b <= a; ++b) e.push_back(lower(v[a], v[b]));
    }
}

void Smoothness::hessianValues(const nlp::Variables&, double* values) const {
  const double h = grid_.dt();
  // ∂² of 12Δ²/h³ − 12Δ(v0 + v1)/h² + 4(v0² + v0 v1 + v1²)/h over (x0, x1, v0, v1), Δ = x1 − x0.
  const double H[4][4] = {{24 / (h * h * h), -24 / (h * h * h), 12 / (h * h), 12 / (h * h)},
                          {-24 / (h * h * h), 24 / (h * h * h), -12 / (h * h), -12 / (h * h)},
                          {12 / (h * h), -12 / (h * h), 8 / h, 4 / h},
                          {12 / (h * h), -12 / (h * h), 4 / h, 8 / h}};
  int k = 0;
  for (int s = 0; s < grid_.intervals(); ++s)
    for (int i = 0; i < grid_.nx(); ++i)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b <= a; ++b) values[k++] = w_[i] * H[a][b];
}

}  // namespace walkex::plan
