// A cost for the NLP layer's small test problems: |x − target|² over the first variable set,
// with its (diagonal) Hessian.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/nlp/problem.hpp"

namespace walkex::test {

class SquaredDistance : public plan::nlp::CostTerm {
 public:
  explicit SquaredDistance(Eigen::VectorXd target)
      : CostTerm("distance"), target_(std::move(target)) {}
  double evaluate(const plan::nlp::Variables& x) const override {
    return (x.segment(0) - target_).squaredNorm();
  }
  void addGradient(const plan::nlp::Variables& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g.head(target_.size()) += 2.0 * (x.segment(0) - target_);
  }
  bool hasHessian() const override { return true; }
  void hessianStructure(const std::vector<plan::nlp::VariableSet>&,
                        std::vector<std::pair<int, int>>& e) const override {
    for (int i = 0; i < target_.size(); ++i) e.emplace_back(i, i);
  }
  void hessianValues(const plan::nlp::Variables&, double* v) const override {
    for (int i = 0; i < target_.size(); ++i) v[i] = 2.0;
  }

 private:
  Eigen::VectorXd target_;
};

}  // namespace walkex::test
