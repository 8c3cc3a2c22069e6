// The WheelSpeedDifference cost term (plan/costs.hpp lists them all); what it sums, and its
// equation, are in the class comment. Quadratic in the node variables: its Hessian is exact and
// constant.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"

namespace walkex::plan {

/// Wheel speed difference for the pairs LF/RF and LH/RH: Σ_samples (v_i − v_j)², v = r ω, over
/// the grid's nodes and interior points (the spline's rates there).
/// Eq. 5 of the paper squares the speeds first, (v_i² − v_j²)²: near standstill — at the start
/// and end of a maneuver, where the pairs differ most — that is (v_i + v_j)² ≈ 0.04 (m/s)² times
/// weaker than at cruise, and it did not cut the largest difference measurably (0.20 → 0.19 m/s
/// at weight 1, 0.15 at 100). The plain difference does what the cost is for.
class WheelSpeedDifference : public nlp::CostTerm {
 public:
  WheelSpeedDifference(const Grid& grid, std::vector<std::array<int, 2>> pairs, double radius,
                       double weight);
  double evaluate(const nlp::Variables& v) const override;
  void addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const override;
  bool hasHessian() const override { return true; }
  void hessianStructure(const std::vector<nlp::VariableSet>& sets,
                        std::vector<std::pair<int, int>>& e) const override;
  void hessianValues(const nlp::Variables& v, double* values) const override;

 private:
  const Grid& grid_;
  std::vector<std::array<int, 2>> pairs_;
  double r_, w_;
};

}  // namespace walkex::plan
