#include "walkex/plan/costs/terminal_posture.hpp"

#include "cost_detail.hpp"

namespace walkex::plan {

using detail::kX;
using detail::setOffset;

TerminalPosture::TerminalPosture(const Grid& grid, const Eigen::VectorXd& nominal,
                                 std::vector<int> joints, double weight)
    : CostTerm("terminal_posture"),
      grid_(grid),
      nominal_(nominal),
      joints_(std::move(joints)),
      w_(weight) {}

double TerminalPosture::evaluate(const nlp::Variables& v) const {
  const auto x = v.segment(kX).segment(grid_.intervals() * grid_.nx(), grid_.nx());
  double f = 0.0;
  for (int j : joints_) f += w_ * (x[j] - nominal_[j]) * (x[j] - nominal_[j]);
  return f;
}

void TerminalPosture::addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const int o = v.offset(kX) + grid_.intervals() * grid_.nx();
  const auto x = v.segment(kX).segment(grid_.intervals() * grid_.nx(), grid_.nx());
  for (int j : joints_) g[o + j] += 2.0 * w_ * (x[j] - nominal_[j]);
}

void TerminalPosture::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                       std::vector<std::pair<int, int>>& e) const {
  const int o = setOffset(sets, kX) + grid_.intervals() * grid_.nx();
  for (int j : joints_) e.emplace_back(o + j, o + j);
}

void TerminalPosture::hessianValues(const nlp::Variables&, double* values) const {
  for (size_t i = 0; i < joints_.size(); ++i) values[i] = 2.0 * w_;
}

}  // namespace walkex::plan
