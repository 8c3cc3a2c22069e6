// The whole-body planner (issue [planner]): a goal and the scenario's map in, a Reference out.
// Collocation on a cubic Hermite spline (collocation.hpp), the constraints of constraints.hpp,
// the costs of costs.hpp, solved by Ipopt through the NLP layer. Configuration (limits, weights,
// Ipopt options) from assets/plan/planner.yaml.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walkex/interface/reference.hpp"
#include "walkex/model/model.hpp"
#include "walkex/plan/nlp/hessian_check.hpp"
#include "walkex/plan/nlp/ipopt_solver.hpp"
#include "walkex/plan/self_collision.hpp"
#include "walkex/plan/sphere_cover.hpp"
#include "walkex/terrain/height_field.hpp"

namespace walkex::plan {

/// A choice made per maneuver (planner.yaml `{drive: …, step: …}`).
template <class T>
struct PerManeuver {
  T drive{}, step{};
  const T& of(bool stepping) const { return stepping ? step : drive; }
};

struct PlannerConfig {
  std::string source;
  double intervals_per_s = 1.0;  ///< collocation intervals per second of plan
  int points_per_interval = 2;   ///< constraint points per interval: the node and interior ones
  double drive_speed = 0.5;      ///< m/s: sets a drive's duration from its distance
  double min_duration = 4.0;     ///< s
  /// Joint-limit rows at the nodes too, where they repeat the variable bounds (JointLimitsAlong),
  /// per maneuver: without them the drive solves in fewer iterations; the stepping plans reached
  /// without them tracked worse (docs/plan.md). Both true when planner.yaml does not say.
  PerManeuver<bool> joint_limit_rows_at_nodes{true, true};
  /// A cold solve first replaces its straight-line guess by the solution of the problem's QP at
  /// it (nlp/local_qp.hpp), this many times, per maneuver (0: not at all, the default).
  PerManeuver<int> first_guess_qp_steps;
  /// With QP steps, the solve starts from the last QP's multipliers too: a primal-dual start at
  /// barrier parameter `mu`, the point and multipliers pushed `push` inside their bounds (Ipopt's
  /// warm_start_*). Off: from the QP's primal solution alone (docs/plan.md "The QP first guess's
  /// multipliers").
  struct QpMultipliers {
    bool enabled = false;
    double mu = 1e-3, push = 1e-3;
  } first_guess_qp_multipliers;
  double wheel_radius = 0.0;      ///< m; 0: the model's wheelRadius() (the Planner fills it in)
  double stability_margin = 0.3;  ///< m, inside the support polygon
  double min_base_height = 0.0;   ///< m: the base's origin above the map under it (0: no row)
  double swing_clearance_inset = 0.5;  ///< s into a swing from which the clearance holds
  double joint_limit_margin = 0.005;   ///< rad (m): the plan keeps this far inside the joint limits
                                       ///< (the cubic overshoots between points)
  double base_roll_pitch_max = 5.0 * M_PI / 180.0;     ///< rad, eq. 2
  double base_angular_rate_max = 10.0 * M_PI / 180.0;  ///< rad/s, eq. 2 (on the rpy rates)
  double shovel_speed_max = 0.5;                       ///< m/s, eq. 3
  double self_collision_min_distance =
      0.2;  ///< m: arm to body and front legs (the NLP's sphere covers; plans are checked with FCL)
  bool self_collision_constraint =
      true;  ///< false: the NLP leaves self-collision out (plans are still checked)
  double self_collision_cell = 0.3;        ///< m: the sphere covers' cell size
  double self_collision_softness = 0.005;  ///< m: 1/k of the smooth minimum (constraints.hpp)
  double w_terminal_posture = 10.0, w_wheel_speed_difference = 10.0, w_smoothness_base = 1.0,
         w_smoothness_base_rotation = 10.0, w_smoothness_joints = 0.1, w_smoothness_wheels = 0.01,
         w_arm_effort = 1.0, w_base_attitude = 100.0;
  /// Σ (wheel spin rate)² dt while stepping (RateEffort "wheel_rolling"; 0: none, the default)
  double w_wheel_rolling_step = 0.0;
  /// Σ (z − z_start)² dt while stepping (BaseHold "base_height"; 0: none, the default)
  double w_base_height_step = 0.0;
  nlp::IpoptOptions ipopt;
  /// ipopt.drive / ipopt.step: the algorithm's choices per maneuver, over the shared ones. The
  /// stepping plans' tracked figures moved with the optimum a changed solve reached, so the step
  /// problem keeps Ipopt's defaults where the drive has faster ones (docs/plan.md).
  struct AlgorithmChoices {
    std::optional<std::string> linear_solver, mumps_ordering, limited_memory_aug_solver, mu_oracle,
        alpha_for_y, jacobian_regularization;
    std::optional<int> newton_after;
    /// newton_regularization: first, increase, carry_until
    std::optional<double> hessian_perturbation_first, hessian_perturbation_increase,
        hessian_regularization_carry_until;
    std::optional<std::vector<std::string>> hessian_without;                 ///< kConstraintSets
    std::optional<std::map<std::string, double>> hessian_multiplier_floors;  ///< kConstraintSets
    void applyTo(nlp::IpoptOptions& o) const {
      if (hessian_without) o.hessian_without = *hessian_without;
      if (hessian_multiplier_floors) o.hessian_multiplier_floors = *hessian_multiplier_floors;
      if (newton_after) o.newton_after = *newton_after;
      if (hessian_perturbation_first) o.hessian_perturbation_first = *hessian_perturbation_first;
      if (hessian_perturbation_increase)
        o.hessian_perturbation_increase = *hessian_perturbation_increase;
      if (hessian_regularization_carry_until)
        o.hessian_regularization_carry_until = *hessian_regularization_carry_until;
      if (linear_solver) o.linear_solver = *linear_solver;
      if (mumps_ordering) o.mumps_ordering = *mumps_ordering;
      if (jacobian_regularization) o.jacobian_regularization = *jacobian_regularization;
      if (limited_memory_aug_solver) o.limited_memory_aug_solver = *limited_memory_aug_solver;
      if (mu_oracle) o.mu_oracle = *mu_oracle;
      if (alpha_for_y) o.alpha_for_y = *alpha_for_y;
    }
  };
  AlgorithmChoices drive_ipopt, step_ipopt;
  /// Constraints left out of the problem, by name (kLeaveOut): a diagnosis of which rows cost a
  /// solve its iterations (docs/plan.md "What the iterations are"), never set by planner.yaml
  /// (`walkex plan --leave-out`). A plan solved without them breaks them: not one to run.
  std::vector<std::string> leave_out;
  nlp::IpoptOptions ipoptFor(bool stepping) const {
    nlp::IpoptOptions o = ipopt;
    (stepping ? step_ipopt : drive_ipopt).applyTo(o);
    return o;
  }
};

/// The planner's constraint sets, by name (ipopt.hessian_without and hessian_multiplier_floors
/// can name them).
inline constexpr std::array<const char*, 7> kConstraintSets = {
    "wheel_contact", "wheel_rolling", "support_polygon", "base_clearance",
    "shovel_speed",  "joint_limits",  "self_collision"};
/// What PlannerConfig::leave_out can name: a constraint set, or "side_slip", the rolling rows
/// along the axle (the spin rows stay).
inline constexpr std::array<const char*, kConstraintSets.size() + 1> kLeaveOut = [] {
  std::array<const char*, kConstraintSets.size() + 1> names{};
  for (std::size_t i = 0; i < kConstraintSets.size(); ++i) names[i] = kConstraintSets[i];
  names.back() = "side_slip";
  return names;
}();
/// Parses planner.yaml text; `source` names it in errors (file, line, field).
PlannerConfig parsePlannerConfig(const std::string& yaml_text, const std::string& source);
PlannerConfig loadPlannerConfig(const std::string& path);
std::string defaultPlannerPath();  ///< assets/plan/planner.yaml

/// Drive to a base pose: x, y in I, yaw (rad), from the start configuration. All four wheels
/// stay in stance.
struct DriveGoal {
  double x = 0.0, y = 0.0, yaw = 0.0;
  double duration = 0.0;        ///< s; 0: from the distance and drive_speed
  Eigen::VectorXd end_posture;  ///< the model configuration whose joints the terminal posture cost
                                ///< aims at; empty: nominal
};

/// A stepping maneuver: the base moved by (forward, left, turn) in the start's frame while the
/// legs step one at a time in `order` (LF 0, RF 1, LH 2, RH 3), `cycles` times; each step a
/// weight shift, then the swing with the wheel `clearance` above the map.
struct StepGoal {
  double forward = 0.0, left = 0.0, turn = 0.0;  ///< m, m, rad
  std::array<int, 4> order{2, 0, 3, 1};          ///< LH, LF, RH, RF
  int cycles = 1;
  double settle_s = 1.5, shift_s = 1.5, swing_s = 2.5;
  double clearance = 0.15;  ///< m
};

struct Plan {
  interface::Reference reference;  ///< at the control rate
  nlp::SolveReport report;
  std::vector<std::pair<std::string, double>> costs;  ///< final value per cost term
  Eigen::MatrixXd x, xd;  ///< node values (n_x × nodes), planner coordinates
  double duration = 0.0;
  int intervals = 0;
  /// The solve started from the warm plan given; false without one, or when it had another
  /// shape (other nodes or coordinates: solved from the straight-line guess).
  bool warm_started = false;
  /// The warm plan's multipliers (report.duals) started the solve too: it had this problem's
  /// nodes and rows.
  bool warm_multipliers = false;
  /// The QP steps the first guess took (PlannerConfig::first_guess_qp_steps); their time is in
  /// report.solve_time_s, their iterations are not in report.iterations.
  struct FirstGuess {
    int qp_steps = 0, qp_iterations = 0;
    double seconds = 0.0;
    bool multipliers =
        false;  ///< the solve started from the last QP's multipliers (first_guess_qp_multipliers)
  } first_guess;
  std::vector<std::string> left_out;  ///< PlannerConfig::leave_out: what it was solved without
  ClosestApproach self_collision;     ///< of the reference, by FCL on the URDF's shapes
  double self_collision_min_distance = 0.0;  ///< what it is held to (planner.yaml)
};

class Planner {
 public:
  Planner(const model::Model& model, const terrain::HeightField& map, PlannerConfig config);
  /// `q_start`: the model configuration the machine stands in. `warm`: a previous plan of the
  /// same shape to start from (nullptr: a straight-line guess).
  Plan drive(const Eigen::VectorXd& q_start, const DriveGoal& goal, double control_dt = 0.01,
             const Plan* warm = nullptr) const;
  /// Ipopt's derivative checker on the drive problem (no solve): errors and the entries named.
  nlp::SolveReport checkDerivatives(const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                    int intervals) const;
  /// Steps (three legs in stance while one swings), the arm free to move the CoM. `warm` as for
  /// drive().
  Plan step(const Eigen::VectorXd& q_start, const StepGoal& goal, double control_dt = 0.01,
            const Plan* warm = nullptr) const;
  /// Ipopt's derivative checker on the step problem: swing clearance, the stance triangles'
  /// stability, lifted wheels free of the rolling constraints; at the point `warm_iterations`
  /// Ipopt iterations from the straight-line guess (0: at the guess).
  nlp::SolveReport checkDerivatives(const Eigen::VectorXd& q_start, const StepGoal& goal,
                                    int warm_iterations) const;
  /// The Lagrangian's Hessian (ipopt.hessian: exact) of the drive / step problem against central
  /// differences of its gradient, with multipliers drawn N(0, 1) from `seed`; the step problem at
  /// the point `warm_iterations` in. `with_constraints` false: the costs' Hessian alone is
  /// compared with the whole Lagrangian's differences (which must then fail).
  nlp::HessianCheck checkHessian(const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                 int intervals, unsigned seed, bool with_constraints = true) const;
  nlp::HessianCheck checkHessian(const Eigen::VectorXd& q_start, const StepGoal& goal,
                                 int warm_iterations, unsigned seed) const;
  /// Ipopt on the local QP of `at`'s problem (nlp/local_qp.hpp): the drive's or the step's costs
  /// with its constraints linearized at `at`'s nodes, started from the same straight-line guess
  /// as the plan's own solve. `at` must be a converged plan of this goal; it is then the QP's
  /// solution, and the QP's solve is the floor under the NLP's (docs/plan.md).
  struct LocalQpSolve {
    nlp::SolveReport report;
    Eigen::MatrixXd x, xd;  ///< the QP's solution nodes, as Plan::x, Plan::xd
  };
  LocalQpSolve localQp(const Eigen::VectorXd& q_start, const DriveGoal& goal, const Plan& at,
                       const nlp::IpoptOptions& options) const;
  LocalQpSolve localQp(const Eigen::VectorXd& q_start, const StepGoal& goal, const Plan& at,
                       const nlp::IpoptOptions& options) const;
  const PlannerConfig& config() const { return cfg_; }
  /// Called after every Ipopt iteration of drive() and step() (a solve takes seconds to minutes).
  void onProgress(nlp::ProgressFn fn) { progress_ = std::move(fn); }

 private:
  Plan solveAndSample(struct Built& built, double duration, int intervals, double control_dt,
                      const struct Gait& gait) const;
  const model::Model& model_;
  const terrain::HeightField& map_;
  PlannerConfig cfg_;
  CollisionPairs shapes_;   // from the model's URDF
  CollisionCovers covers_;  // of shapes_
  nlp::ProgressFn progress_;
};

}  // namespace walkex::plan
