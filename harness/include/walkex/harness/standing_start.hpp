// How a run starts: the machine at the nominal posture, at its start pose, dropped onto the truth
// terrain (wheels just touching), settled for 2 s in the bare simulation under a stiff joint hold,
// so the twin can start with its actuators already holding the machine (a machine that is standing,
// not one being switched on in mid-air).
#pragma once

#include <array>

#include <Eigen/Core>

#include "walkex/model/model.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/simulation.hpp"

namespace walkex::harness {

struct StandingStart {
  Eigen::VectorXd q_dropped;  ///< nominal posture with the lowest wheel touching
  Eigen::VectorXd q;          ///< after settling
  Eigen::VectorXd efforts;    ///< per joint: what the hold applies at rest
  /// The wheels' soil shear at rest: on a slope, what holds the machine there (the run's twin
  /// starts with it, so the machine does not first slide until its tyres build it up again).
  std::array<twin::WheelSoilContact, twin::Simulation::kWheels> soil{};
  double wall_s = 0.0;  ///< how long settling took (timing: a sweep's per-run overhead)
};

/// Where the machine is set down: the base's ground position and heading.
struct StartPose {
  double x = 0.0, y = 0.0;  ///< m
  double yaw = 0.0;         ///< rad, counter-clockwise from +x
};

/// std::out_of_range naming the wheel when a wheel of the nominal posture at `pose` is off the
/// terrain's truth.
StandingStart settleStanding(const model::Model& model, const terrain::Terrain& terrain,
                             const StartPose& pose = {});

}  // namespace walkex::harness
