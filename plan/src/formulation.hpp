// The planner's NLP assembled from small factories (towr's NlpFormulation): the variables and
// their bounds, the first guess, the constraint sets, the costs. A drive and a stepping maneuver
// are the same problem; a gait with swings makes it a stepping one.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "walkex/plan/collocation.hpp"
#include "walkex/plan/constraints.hpp"
#include "walkex/plan/nlp/problem.hpp"
#include "walkex/plan/plan_kinematics.hpp"
#include "walkex/plan/planner.hpp"

namespace walkex::plan {

/// The problem and what its components refer to (stable addresses).
struct Built {
  std::unique_ptr<PlanKinematics> kin;
  std::unique_ptr<Grid> grid;
  std::unique_ptr<LegFrames> legs;
  nlp::Problem problem;
  bool warm_started = false;  ///< the first guess was the warm plan (it had this problem's shape)
  /// The warm plan's multipliers, when it has this problem's nodes.
  const nlp::Duals* warm_duals = nullptr;
};

/// A drive to `goal` (with `gait`'s swings and `clearance`: a stepping maneuver) from q_start,
/// over `intervals` of a plan `duration` long; from `warm`'s nodes where it has this shape.
std::unique_ptr<Built> buildDrive(const model::Model& model, const terrain::HeightField& map,
                                  const PlannerConfig& cfg, const CollisionCovers& covers,
                                  const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                  int intervals, double duration, const Plan* warm,
                                  const Gait& gait = {}, double clearance = 0.0);

/// The goal's duration, or one from the distance at the transcription's drive speed.
double driveDuration(const PlannerConfig& cfg, const Eigen::VectorXd& q_start,
                     const DriveGoal& goal);
int intervalsFor(const PlannerConfig& cfg, double duration);

Gait stepGait(const StepGoal& s, double& duration);

/// The step problem: the base's goal from the start's frame, the gait's timing, its intervals.
struct StepProblem {
  Gait gait;
  double duration = 0.0;
  int intervals = 0;
  std::unique_ptr<Built> built;
};

StepProblem buildStep(const model::Model& model, const terrain::HeightField& map,
                      const PlannerConfig& cfg, const CollisionCovers& covers,
                      const Eigen::VectorXd& q_start, const StepGoal& s,
                      const Plan* warm = nullptr);

}  // namespace walkex::plan
