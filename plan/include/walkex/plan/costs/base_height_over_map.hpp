// The BaseHeightOverMap cost term (plan/costs.hpp lists them all); what it sums, and its equation,
// are in the class comment.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"
#include "walkex/terrain/height_field.hpp"

namespace walkex::plan {

/// The base's height over the map held at the start's: Σ_k w (z_k − h(x_k, y_k) − c)² dt over the
/// nodes, c = z_0 − h(x_0, y_0). On flat ground that is the start height; over a slope or a hill
/// the body follows the ground. Without it a drive with a turn lifted the base from 0.86 to
/// 1.44 m on flat ground (nothing in the task asks for it; docs/plan-decisions.md). Exact
/// Hessian: the bilinear map's only second derivative is its twist h_xy.
class BaseHeightOverMap : public nlp::CostTerm {
 public:
  BaseHeightOverMap(const Grid& grid, const terrain::HeightField& map, double clearance,
                    double weight);
  double evaluate(const nlp::Variables& v) const override;
  void addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const override;
  bool hasHessian() const override { return true; }
  void hessianStructure(const std::vector<nlp::VariableSet>& sets,
                        std::vector<std::pair<int, int>>& e) const override;
  void hessianValues(const nlp::Variables& v, double* values) const override;

 private:
  const Grid& grid_;
  const terrain::HeightField& map_;
  double c_, w_;
};

}  // namespace walkex::plan
