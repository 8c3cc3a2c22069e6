// A scenario file (assets/scenarios/*.yaml): terrain, seed, duration, the scripted reference and
// the pass thresholds of `walkex run`. Strict: unknown keys and bad values fail on one line
// naming the file, line and field.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/model.hpp"

namespace walkex::harness {

struct Scenario {
  std::string source;
  std::string name;          ///< the file's stem
  std::string terrain_path;  ///< resolved against the scenario's folder
  std::uint64_t seed = 1;
  double duration_s = 10.0;
  double control_rate_hz = 100.0;
  enum class Motion {
    kStand,
    kPostureSine,
    kDriveStraight,
    kPlanDrive,
    kPlanStep
  } motion = Motion::kStand;
  /// plan_drive: the goal in the start's base frame, planned on the terrain's map.
  struct PlanDrive {
    double forward = 0.0, left = 0.0, turn = 0.0;  ///< m, m, rad
    double duration = 0.0;                         ///< s; 0: the planner's choice
    double start_delay = 1.0;                      ///< s of standing before the plan starts
  } plan_drive;
  /// plan_step: the base moved by (forward, left, turn) while the legs step LH, LF, RH, RF.
  struct PlanStep {
    double forward = 0.0, left = 0.0, turn = 0.0;
    int cycles = 1;
    double clearance = 0.15;
    double start_delay = 1.0;
  } plan_step;
  control::PostureSine sine;
  control::StraightDrive drive;
  /// Sensor faults the twin injects (the estimator's checks): a GNSS outage, one outlier fix.
  struct SensorFaults {
    double gnss_outage_start_s = -1.0, gnss_outage_duration_s = 0.0;  ///< start < 0: none
    double gnss_outlier_at_s = -1.0;                                  ///< < 0: none
    double gnss_outlier_m =
        2.0;  ///< the first fix at or after gnss_outlier_at_s is off by this along x
  } sensor_faults;
  /// metric name → the largest value that passes
  std::map<std::string, double> pass_max;
};

Scenario loadScenario(const std::string& path);

/// The scenario's scripted reference (stand, posture_sine, drive_straight, drive_arc) from the
/// configuration q0 the machine stands in. Throws for planned maneuvers (plan_drive, plan_step:
/// those come from the planner).
interface::Reference scriptedReference(const model::Model& model, const Scenario& s,
                                       const Eigen::VectorXd& q0);

}  // namespace walkex::harness
