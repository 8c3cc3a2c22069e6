// The planner's cost terms on the node variables (sets "x" and "xd"), weights from planner.yaml.
// All are quadratic in the variables: each gives its exact (constant) Hessian.
#pragma once

#include <array>
#include <string>
#include <vector>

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
