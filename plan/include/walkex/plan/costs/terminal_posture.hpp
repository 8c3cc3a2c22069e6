// The TerminalPosture cost term (plan/costs.hpp lists them all); what it sums, and its equation,
// are in the class comment. Quadratic in the node variables: its Hessian is exact and constant.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"

namespace walkex::plan {

/// Nominal-posture terminal cost (eq. 4): Σ_j w (x_N,j − x_nominal,j)² over the joints but the
/// wheels (their spin angle is no posture).
class TerminalPosture : public nlp::CostTerm {
 public:
  TerminalPosture(const Grid& grid, const Eigen::VectorXd& nominal, std::vector<int> joints,
                  double weight);
  double evaluate(const nlp::Variables& v) const override;
  void addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const override;
  bool hasHessian() const override { return true; }
  void hessianStructure(const std::vector<nlp::VariableSet>& sets,
                        std::vector<std::pair<int, int>>& e) const override;
  void hessianValues(const nlp::Variables& v, double* values) const override;

 private:
  const Grid& grid_;
  Eigen::VectorXd nominal_;
  std::vector<int> joints_;
  double w_;
};

}  // namespace walkex::plan
