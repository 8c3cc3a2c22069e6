// Scripted whole-body references (the planner comes with issue [planner]): standing, base
// posture sines with the wheels kept in place by leg IK, and straight driving with rolling-
// consistent wheel trajectories and nominal joints. They produce the Reference type the planner
// will, with every derived field (contact points, their velocities, the shovel) filled from the
// model's kinematics. Each starts from the measured configuration with the base levelled (its
// heading kept) and the legs moved so that the wheels stay where they stand.
#pragma once

#include <limits>

#include <Eigen/Core>

#include "walkex/interface/reference.hpp"
#include "walkex/model/model.hpp"

namespace walkex::control {

struct PostureSine {
  double height_amplitude = 0.0;  ///< m
  double roll_amplitude = 0.0;    ///< rad
  double pitch_amplitude = 0.0;   ///< rad
  double frequency = 0.1;         ///< Hz
};

struct StraightDrive {
  double speed = 0.5;     ///< m/s along the base's initial heading (negative: reverse)
  double distance = 5.0;  ///< m, along the path
  /// 1/m: 0 drives straight; otherwise the base follows an arc (positive: to the left) and
  /// every wheel is steered about the arc's centre (each hub's heading ⟂ its line to the
  /// centre, the legs' HAA/HFE/STEER by IK) and spins with its own ground speed.
  double curvature = 0.0;
  double acceleration = 0.25;  ///< m/s², ramps at both ends
  double start_delay = 1.0;    ///< s of standing before it starts
  /// rad: the base's heading (the wheels turned to it in place during the start delay); NaN:
  /// the heading it stands at.
  double heading = std::numeric_limits<double>::quiet_NaN();
};

/// Stands at q_start for `duration`, levelled from it by at most 0.5° (the tilt a settled machine
/// has left on flat ground; on a slope the legs' give is kept), at the heading `yaw` (rad; NaN:
/// q_start's). Two points, held: its memory does not grow with the duration.
interface::Reference standReference(const model::Model& model, const Eigen::VectorXd& q_start,
                                    double duration, double dt,
                                    double yaw = std::numeric_limits<double>::quiet_NaN());
/// Base height/roll/pitch sines about q_start levelled at `yaw`; the wheels stay where they are
/// (leg IK). One period is sampled and repeated when it is a whole number of samples (0.1 Hz at
/// 100 Hz: 1 000), otherwise the whole duration.
interface::Reference postureSineReference(const model::Model& model, const Eigen::VectorXd& q_start,
                                          const PostureSine& sine, double duration, double dt,
                                          double yaw = std::numeric_limits<double>::quiet_NaN());
/// When the drive has stopped: start delay, ramps and cruise (s from the reference's start).
double straightDriveEndTime(const StraightDrive& drive);
/// Drives straight or along an arc; then stands until `duration` (sampled until a second after
/// it stops, then held).
interface::Reference straightDriveReference(const model::Model& model,
                                            const Eigen::VectorXd& q_start,
                                            const StraightDrive& drive, double duration, double dt);

/// The configuration with the base levelled and the legs moved by solveLegIk so that the wheel
/// centres stay where they are: as far towards level as the legs reach within their joint limits
/// (on a slope too steep for them the base keeps part of its tilt). `yaw`: the base's heading
/// (rad; NaN: q's own), the wheels turned in place with it. `max_level`: the largest fraction of
/// the tilt taken out (0: the tilt kept, the heading alone turned).
Eigen::VectorXd levelledConfiguration(const model::Model& model, const Eigen::VectorXd& q,
                                      double yaw = std::numeric_limits<double>::quiet_NaN(),
                                      double max_level = 1.0);

/// Moves each leg's HAA, HFE and STEER so that its wheel centre reaches `centers[leg]` and its
/// heading `headings[leg]` (damped Gauss–Newton on the model's Jacobians; a least-squares
/// compromise when both cannot be met, a heading error of 1 rad weighing like `heading_weight`
/// metres). Returns the worst position residual, m.
double solveLegIk(const model::Model& model, Eigen::VectorXd& q,
                  const std::array<Eigen::Vector3d, interface::kLegs>& centers,
                  const Eigen::Vector4d& headings, double heading_weight = 0.3);

}  // namespace walkex::control
