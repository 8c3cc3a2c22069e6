#include "walkex/plan/costs/base_height_over_map.hpp"

#include "cost_detail.hpp"

namespace walkex::plan {

using detail::kX;
using detail::setOffset;

BaseHeightOverMap::BaseHeightOverMap(const Grid& grid, const terrain::HeightField& map,
                                     double clearance, double weight)
    : CostTerm("base_height_drive"), grid_(grid), map_(map), c_(clearance), w_(weight) {}

double BaseHeightOverMap::evaluate(const nlp::Variables& v) const {
  const auto x = v.segment(kX);
  double f = 0.0;
  for (int k = 0; k < grid_.nodes(); ++k) {
    const int o = k * grid_.nx();
    const double r = x[o + 2] - map_.height(x[o], x[o + 1]) - c_;
    f += w_ * r * r * grid_.dt();
  }
  return f;
}

void BaseHeightOverMap::addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const auto x = v.segment(kX);
  const int off = v.offset(kX);
  for (int k = 0; k < grid_.nodes(); ++k) {
    const int o = k * grid_.nx();
    const double r = x[o + 2] - map_.height(x[o], x[o + 1]) - c_;
    const Eigen::Vector3d n = map_.normal(x[o], x[o + 1]);  // −∇h = (n_x, n_y)/n_z
    const double s = 2.0 * w_ * r * grid_.dt();
    g[off + o] += s * n.x() / n.z();
    g[off + o + 1] += s * n.y() / n.z();
    g[off + o + 2] += s;
  }
}

void BaseHeightOverMap::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                         std::vector<std::pair<int, int>>& e) const {
  const int off = setOffset(sets, kX);
  for (int k = 0; k < grid_.nodes(); ++k) {
    const int o = off + k * grid_.nx();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j) e.emplace_back(o + i, o + j);
  }
}

void BaseHeightOverMap::hessianValues(const nlp::Variables& v, double* values) const {
  // 2w dt (∇r ∇rᵀ + r ∇²r), ∇r = (−h_x, −h_y, 1), ∇²r = −h_xy in (x, y) off the diagonal.
  const auto x = v.segment(kX);
  int e = 0;
  for (int k = 0; k < grid_.nodes(); ++k) {
    const int o = k * grid_.nx();
    const double r = x[o + 2] - map_.height(x[o], x[o + 1]) - c_;
    const Eigen::Vector3d n = map_.normal(x[o], x[o + 1]);
    const Eigen::Vector3d d(n.x() / n.z(), n.y() / n.z(), 1.0);
    const double s = 2.0 * w_ * grid_.dt(), twist = map_.twist(x[o], x[o + 1]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j)
        values[e++] = s * (d[i] * d[j] - (i == 1 && j == 0 ? r * twist : 0.0));
  }
}

}  // namespace walkex::plan
