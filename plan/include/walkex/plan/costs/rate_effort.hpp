// The RateEffort cost term (plan/costs.hpp lists them all); what it sums, and its equation, are in
// the class comment. Quadratic in the node variables: its Hessian is exact and constant.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"

namespace walkex::plan {

/// Rate effort: Σ_k w ẋ_k,j² dt over some joints. As "arm_effort" over the arm's joints (the
/// arm is not there to move while driving); as "wheel_rolling" over the wheels' spin while
/// stepping: in clay every metre a stance wheel rolls is pushed against the soil's compaction
/// resistance, which three wheels can barely overcome (docs/plan-decisions.md), so a stepping plan
/// should move its base with the legs, not by rolling.
class RateEffort : public nlp::CostTerm {
 public:
  RateEffort(std::string name, const Grid& grid, std::vector<int> joints, double weight);
  double evaluate(const nlp::Variables& v) const override;
  void addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const override;
  bool hasHessian() const override { return true; }
  void hessianStructure(const std::vector<nlp::VariableSet>& sets,
                        std::vector<std::pair<int, int>>& e) const override;
  void hessianValues(const nlp::Variables& v, double* values) const override;

 private:
  const Grid& grid_;
  std::vector<int> joints_;
  double w_;
};

}  // namespace walkex::plan
