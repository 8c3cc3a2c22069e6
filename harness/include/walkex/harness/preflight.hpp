// The field runner's go/no-go checks before a maneuver, from what a listening window on the bus
// showed: every ECU's heartbeat, every signal fresh and physically plausible, the state estimate
// converged, the plan's start where the machine stands, the bus load. One row per check; any
// no-go refuses the start.
#pragma once

#include <string>
#include <vector>

#include "walkex/can/can_interface.hpp"
#include "walkex/interface/estimated_state.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/sensor_config.hpp"

namespace walkex::harness {

struct PreflightCheck {
  std::string name;
  bool go = false;
  std::string detail;  ///< the figures, or what is wrong
};

struct PreflightLimits {
  double heartbeat_age_s = 0.35;    ///< ECU heartbeats come every 0.1 s
  double signal_age_periods = 3.0;  ///< per-tick signals: at most this many control periods old
  double slow_signal_age_s = 0.35;  ///< GNSS, machine state: 10 Hz
  double joint_limit_margin =
      0.05;                        ///< rad or m beyond the URDF's limits still counts as plausible
  double gravity_tolerance = 0.1;  ///< |specific force| within (1 ± this)·g standing
  double max_rate_standing = 0.2;  ///< rad/s on either gyro
  double antenna_baseline_tolerance_m = 0.1;
  double max_position_sigma_m = 0.05, max_tilt_sigma_deg = 0.5, max_yaw_sigma_deg = 1.0;
  double start_xy_m = 0.3, start_yaw_deg = 5.0,
         start_joint = 0.1;   ///< the plan's start against the machine
  double max_bus_load = 0.5;  ///< of the bitrate, each bus
  double bitrate = 1e6;
};

struct PreflightInput {
  const model::Model* model = nullptr;
  const can::CanInterface* bus = nullptr;
  const interface::Measurement* measurement = nullptr;
  const interface::EstimatedState* estimate = nullptr;  ///< null: the estimator never initialised
  const interface::Reference* reference = nullptr;
  const std::string* plan_error = nullptr;  ///< a plan that failed its checks: no-go
  std::string plan_summary;                 ///< what the maneuver is, for the "plan valid" row
  const model::SensorConfig* sensors = nullptr;
  double control_period_s = 0.01;
  double window_s = 2.0;                    ///< how long the bus was listened to
  std::array<double, 2> bits_before{0, 0};  ///< CanInterface::receivedBits at the window's start
};

std::vector<PreflightCheck> preflightChecks(const PreflightInput& in,
                                            const PreflightLimits& limits = {});
bool allGo(const std::vector<PreflightCheck>& checks);
/// The go/no-go table as printed for the operator.
std::string preflightTable(const std::vector<PreflightCheck>& checks);
/// The first no-go as one line: "<check>: <detail>".
std::string firstNoGo(const std::vector<PreflightCheck>& checks);

}  // namespace walkex::harness
