#include "walkex/plan/costs/base_hold.hpp"

#include "cost_detail.hpp"

namespace walkex::plan {

using detail::kX;
using detail::setOffset;

BaseHold::BaseHold(std::string name, const Grid& grid, std::vector<std::pair<int, double>> targets,
                   double weight)
    : CostTerm(std::move(name)), grid_(grid), targets_(std::move(targets)), w_(weight) {}

double BaseHold::evaluate(const nlp::Variables& v) const {
  const auto x = v.segment(kX);
  double f = 0.0;
  for (int k = 0; k < grid_.nodes(); ++k)
    for (const auto& [i, target] : targets_)
      f += w_ * std::pow(x[k * grid_.nx() + i] - target, 2) * grid_.dt();
  return f;
}

void BaseHold::addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const auto x = v.segment(kX);
  const int o = v.offset(kX);
  for (int k = 0; k < grid_.nodes(); ++k)
    for (const auto& [i, target] : targets_)
      g[o + k * grid_.nx() + i] += 2.0 * w_ * (x[k * grid_.nx() + i] - target) * grid_.dt();
}

void BaseHold::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                std::vector<std::pair<int, int>>& e) const {
  const int o = setOffset(sets, kX);
  for (int k = 0; k < grid_.nodes(); ++k)
    for (const auto& [i, target] : targets_)
      e.emplace_back(o + k * grid_.nx() + i, o + k * grid_.nx() + i);
}

void BaseHold::hessianValues(const nlp::Variables&, double* values) const {
  for (size_t i = 0; i < targets_.size() * static_cast<size_t>(grid_.nodes()); ++i)
    values[i] = 2.0 * w_ * grid_.dt();
}

}  // namespace walkex::plan
