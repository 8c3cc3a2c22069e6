// How the reference clock paces a plan to the machine (ReferenceClock; controller.yaml's
// reference_pace).
#pragma once

#include <limits>

namespace walkex::control {

struct PaceConfig {
  bool enabled = false;
  double error_start_m = 0.01;  ///< e0: the lag below which the plan runs at its pace
  double error_span_m = 0.03;   ///< from e0 to e0 + span the pace falls to its minimum
  double min_pace = 0.05;       ///< s_min > 0: the clock never stops
  double pace_rate = 2.0;       ///< 1/s: how fast the pace may change
  /// m/s: below this planned base speed the lag along the plan's direction fades out with it
  double direction_speed_mps = 0.15;
  double stall_speed_mps =
      0.02;                 ///< below this speed along the plan the paced base makes no progress
  double patience_s = 2.0;  ///< that long without progress, and the clock stops waiting
  /// m per rad: a swinging leg's joints behind the plan count as lag too, their angle times this
  /// (0: only the base is waited for). Needs the model (ReferenceClock's constructor).
  double limb_lever_m = 0.0;
  /// m: an error across the plan's motion counts as lag too, beyond this (measured like the lag
  /// along it, so it fades out with a slow plan); infinite: only the lag along the motion counts.
  double across_from_m = std::numeric_limits<double>::infinity();
};

}  // namespace walkex::control
