// The Smoothness cost term (plan/costs.hpp lists them all); what it sums, and its equation, are in
// the class comment. Quadratic in the node variables: its Hessian is exact and constant.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"

namespace walkex::plan {

/// Smoothness: the spline's acceleration energy Σ_i w_i ∫ ẍ_i² dt, in closed form per interval
/// (Δ = x_k+1 − x_k, v0, v1 its end rates, h = dt):
///   ∫ ẍ² = 12 Δ²/h³ − 12 Δ (v0 + v1)/h² + 4 (v0² + v0 v1 + v1²)/h.
/// It sees what happens between the nodes, where node-rate differences alone would let the
/// spline wiggle between the constraint points.
class Smoothness : public nlp::CostTerm {
 public:
  Smoothness(const Grid& grid, Eigen::VectorXd weights);
  double evaluate(const nlp::Variables& v) const override;
  void addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const override;
  bool hasHessian() const override { return true; }
  void hessianStructure(const std::vector<nlp::VariableSet>& sets,
                        std::vector<std::pair<int, int>>& e) const override;
  void hessianValues(const nlp::Variables& v, double* values) const override;

 private:
  const Grid& grid_;
  Eigen::VectorXd w_;
};

}  // namespace walkex::plan
