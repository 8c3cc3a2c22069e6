#include "walkex/plan/costs/rate_effort.hpp"

#include "cost_detail.hpp"

namespace walkex::plan {

using detail::kXd;
using detail::setOffset;

RateEffort::RateEffort(std::string name, const Grid& grid, std::vector<int> joints, double weight)
    : CostTerm(std::move(name)), grid_(grid), joints_(std::move(joints)), w_(weight) {}

double RateEffort::evaluate(const nlp::Variables& v) const {
  const auto xd = v.segment(kXd);
  double f = 0.0;
  for (int k = 0; k < grid_.nodes(); ++k)
    for (int j : joints_) f += w_ * std::pow(xd[k * grid_.nx() + j], 2) * grid_.dt();
  return f;
}

void RateEffort::addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const auto xd = v.segment(kXd);
  const int o = v.offset(kXd);
  for (int k = 0; k < grid_.nodes(); ++k)
    for (int j : joints_)
      g[o + k * grid_.nx() + j] += 2.0 * w_ * xd[k * grid_.nx() + j] * grid_.dt();
}

void RateEffort::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                  std::vector<std::pair<int, int>>& e) const {
  const int o = setOffset(sets, kXd);
  for (int k = 0; k < grid_.nodes(); ++k)
    for (int j : joints_) e.emplace_back(o + k * grid_.nx() + j, o + k * grid_.nx() + j);
}

void RateEffort::hessianValues(const nlp::Variables&, double* values) const {
  const size_t n = static_cast<size_t>(grid_.nodes()) * joints_.size();
  for (size_t i = 0; i < n; ++i) values[i] = 2.0 * w_ * grid_.dt();
}

}  // namespace walkex::plan
