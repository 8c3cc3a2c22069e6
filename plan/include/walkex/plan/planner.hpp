// The whole-body planner (issue [planner]): a goal and the scenario's map in, a Reference out.
// Collocation on a cubic Hermite spline (collocation.hpp), the constraints of constraints.hpp,
// the costs of costs.hpp, solved by Ipopt through the NLP layer. Configuration (limits, weights,
// Ipopt options) from assets/plan/planner.yaml.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walkex/interface/reference.hpp"
#include "walkex/model/model.hpp"
#include "walkex/plan/nlp/hessian_check.hpp"
#include "walkex/plan/nlp/ipopt_solver.hpp"
#include "walkex/plan/planner_config.hpp"
#include "walkex/plan/self_collision.hpp"
#include "walkex/plan/sphere_cover.hpp"
#include "walkex/terrain/height_field.hpp"

namespace walkex::plan {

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
  /// Steps (three legs in stance while one swings), the arm free to move the CoM. `warm` as for
  /// drive().
  Plan step(const Eigen::VectorXd& q_start, const StepGoal& goal, double control_dt = 0.01,
            const Plan* warm = nullptr) const;
  const PlannerConfig& config() const { return cfg_; }
  /// Called after every Ipopt iteration of drive() and step() (a solve takes seconds to minutes).
  void onProgress(nlp::ProgressFn fn) { progress_ = std::move(fn); }
  /// Asked after every iteration of the solve: true ends it at that iterate, not converged
  /// (its report says `stopped`); the first-guess QPs finish first (each is short).
  void stopWhen(std::function<bool()> fn) { stop_ = std::move(fn); }

 private:
  friend class PlannerDiagnostics;
  /// The entry points' preconditions on the start configuration and the control period.
  void checkStart(const Eigen::VectorXd& q_start, double control_dt) const;
  Plan solveAndSample(struct Built& built, double duration, int intervals, double control_dt,
                      const struct Gait& gait) const;
  const model::Model& model_;
  const terrain::HeightField& map_;
  PlannerConfig cfg_;
  CollisionPairs shapes_;   // from the model's URDF
  CollisionCovers covers_;  // of shapes_
  nlp::ProgressFn progress_;
  std::function<bool()> stop_;
};

}  // namespace walkex::plan
