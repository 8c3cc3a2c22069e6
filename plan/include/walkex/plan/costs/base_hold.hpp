// The BaseHold cost term (plan/costs.hpp lists them all); what it sums, and its equation, are in
// the class comment. Quadratic in the node variables: its Hessian is exact and constant.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"

namespace walkex::plan {

/// Base coordinates held near targets: Σ_k w Σ_i (x_k,i − target_i)² dt over the nodes.
/// "base_attitude" holds roll and pitch at 0: eq. 2 boxes them; this keeps them near zero where
/// nothing asks for a tilt (without it the crab drive rolled the base by 3.5°). "base_height"
/// holds z at the start's while stepping: left free, the stepping plans lowered the body to
/// 0.39 m for their widest stance (sideways in mud, where the wheels sink, that body touched the
/// clay) or raised it to 1.0 m (docs/plan-decisions.md).
class BaseHold : public nlp::CostTerm {
 public:
  BaseHold(std::string name, const Grid& grid, std::vector<std::pair<int, double>> targets,
           double weight);
  double evaluate(const nlp::Variables& v) const override;
  void addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const override;
  bool hasHessian() const override { return true; }
  void hessianStructure(const std::vector<nlp::VariableSet>& sets,
                        std::vector<std::pair<int, int>>& e) const override;
  void hessianValues(const nlp::Variables& v, double* values) const override;

 private:
  const Grid& grid_;
  std::vector<std::pair<int, double>> targets_;  ///< (coordinate, target)
  double w_;
};

}  // namespace walkex::plan
