// How the reference clock paces a plan to the machine (ReferenceClock; controller.yaml's
// reference_pace).
#pragma once

#include <limits>

#include "walkex/common/config/field.hpp"

namespace walkex::control {

struct PaceConfig {
  bool enabled = false;
  double error_start_m = 0.01;   ///< e0: the lag below which the plan runs at its pace
  double error_span_m = 0.03;    ///< from e0 to e0 + span the pace falls to its minimum
  double min_pace = 0.05;        ///< s_min > 0: the clock never stops
  double drive_min_pace = 0.05;  ///< s_min of a drive (ReferencePoint::drive): its wheels' pace
  double pace_rate = 2.0;        ///< 1/s: how fast the pace may change
  /// m/s: below this planned base speed the lag along the plan's direction fades out with it
  double direction_speed_mps = 0.15;
  /// below this speed along the plan the base makes no progress: the paced base is given up on,
  /// and one beyond hold_lag_m is held
  double stall_speed_mps = 0.02;
  double patience_s = 2.0;  ///< that long without progress, and the clock stops waiting
  /// m per rad: a swinging leg's joints behind the plan count as lag too, their angle times this
  /// (0: only the base is waited for). Needs the model (ReferenceClock's constructor).
  double limb_lever_m = 0.0;
  /// m: an error across the plan's motion counts as lag too, beyond this (measured like the lag
  /// along it, so it fades out with a slow plan); infinite: only the lag along the motion counts.
  double across_from_m = std::numeric_limits<double>::infinity();
  /// A stall ends in a hold: the base this far behind the plan along its motion (hold_lag_m) and
  /// making no progress along it (stall_speed_mps), or this far off it across (hold_across_m),
  /// for hold_after_s, and the reference stops where the machine stands
  /// (ReferenceClock::holding). Infinite: never.
  double hold_lag_m = std::numeric_limits<double>::infinity();
  /// m: this far behind, a stall whatever the progress: a machine that creeps on is not followed
  /// by a reference that runs away from it (infinite: never).
  double hold_lag_max_m = std::numeric_limits<double>::infinity();
  double hold_across_m = std::numeric_limits<double>::infinity();
  double hold_after_s = 1.0;

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(enabled).doc("false: the plan's own clock"));
    a(WALKEX_FIELD(error_start_m).in(0.0, 10.0).doc("the lag below which the plan runs at pace"));
    a(WALKEX_FIELD(error_span_m).in(1e-3, 10.0).doc("lag beyond error_start_m to min_pace"));
    a(WALKEX_FIELD(min_pace).in(0.01, 1.0).doc("the clock never stops"));
    a(WALKEX_FIELD(drive_min_pace)
          .in(0.01, 1.0)
          .optional()
          .doc("a drive's s_min: its wheels roll at the pace, and soft soil needs their slip"));
    a(WALKEX_FIELD(pace_rate).in(0.01, 1000.0).units("1/s").doc("how fast the pace may change"));
    a(WALKEX_FIELD(direction_speed_mps)
          .in(1e-3, 10.0)
          .doc("below this planned speed the lag along the plan fades out"));
    a(WALKEX_FIELD(stall_speed_mps).in(0.0, 10.0).doc("slower than this: no progress"));
    a(WALKEX_FIELD(patience_s).in(0.0, 1e4).doc("that long without progress: stop waiting"));
    a(WALKEX_FIELD(limb_lever_m)
          .in(0.0, 100.0)
          .optional()
          .units("m/rad")
          .doc("a swinging leg's joint lag counts as lag, its angle times this"));
    a(WALKEX_FIELD(across_from_m)
          .in(0.0, 10.0)
          .optional()
          .doc("an error across the motion counts as lag beyond this (inf: never)"));
    a(WALKEX_FIELD(hold_lag_m)
          .in(0.0, 100.0)
          .optional()
          .doc("a stall: this far behind the plan along its motion, and no progress (inf: never)"));
    a(WALKEX_FIELD(hold_lag_max_m)
          .in(0.0, 100.0)
          .optional()
          .doc("a stall: this far behind the plan, whatever the progress (inf: never)"));
    a(WALKEX_FIELD(hold_across_m)
          .in(0.0, 100.0)
          .optional()
          .doc("a stall: this far off the plan across its motion (inf: never)"));
    a(WALKEX_FIELD(hold_after_s)
          .in(0.0, 100.0)
          .optional()
          .doc("a stall that lasts this long ends in a hold where the machine stands"));
  }
};

}  // namespace walkex::control
