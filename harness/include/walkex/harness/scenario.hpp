// A scenario file (assets/scenarios/*.yaml): terrain, seed, duration, the scripted reference and
// the pass thresholds of `walkex run`. Strict: unknown keys and bad values fail on one line
// naming the file, line and field.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "walkex/common/config/field.hpp"
#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/harness/pass_limit.hpp"
#include "walkex/harness/scenario_faults.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/model.hpp"
#include "walkex/twin/twin_variation.hpp"

namespace walkex::harness {

/// The scenario's `reference` map: its `type`, and the keys that type takes.
struct ScenarioReference {
  enum class Type { kStand, kPostureSine, kDriveStraight, kDriveArc, kPlanDrive, kPlanStep };
  Type type = Type::kStand;
  struct PostureSine {
    double height_amplitude_m = 0.0, roll_amplitude_deg = 0.0, pitch_amplitude_deg = 0.0;
    double frequency_hz = 0.1;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(height_amplitude_m).in(0.0, 0.5));
      a(WALKEX_FIELD(roll_amplitude_deg).in(0.0, 15.0));
      a(WALKEX_FIELD(pitch_amplitude_deg).in(0.0, 15.0));
      a(WALKEX_FIELD(frequency_hz).in(0.001, 2.0));
    }
  } posture_sine;
  /// drive_straight and drive_arc.
  struct Drive {
    double speed_mps = 0.5, distance_m = 5.0, acceleration_mps2 = 0.25, start_delay_s = 1.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(speed_mps).in(-2.8, 2.8).doc("along the base's heading (< 0: reverse)"));
      a(WALKEX_FIELD(distance_m).in(0.0, 1000.0).doc("along the path"));
      a(WALKEX_FIELD(acceleration_mps2).in(0.01, 5.0).doc("ramps at both ends"));
      a(WALKEX_FIELD(start_delay_s).in(0.0, 1000.0).doc("standing before it starts"));
    }
  } drive;
  /// drive_arc: the base follows an arc, every wheel steered about its centre.
  struct Arc {
    double curvature_per_m = 0.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(curvature_per_m).in(-0.5, 0.5).doc("nonzero; > 0 turns left"));
    }
    void validate(const config::Validation& v) const {
      v.require(curvature_per_m != 0.0, "curvature_per_m",
                "expected a nonzero curvature (use drive_straight for 0)");
    }
  } arc;
  /// plan_drive: the goal in the start's base frame, planned on the terrain's map.
  struct PlanDrive {
    double forward_m = 0.0, left_m = 0.0, turn_deg = 0.0;
    double duration_s = 0.0;  ///< 0: the planner's choice
    double start_delay_s = 1.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(forward_m).in(-100.0, 100.0).doc("goal in the start's base frame"));
      a(WALKEX_FIELD(left_m).in(-100.0, 100.0));
      a(WALKEX_FIELD(turn_deg).in(-180.0, 180.0));
      a(WALKEX_FIELD(duration_s).in(0.1, 1e4).optional().doc("0: the planner's choice"));
      a(WALKEX_FIELD(start_delay_s).in(0.0, 1e4).optional().doc("standing before the plan"));
    }
  } plan_drive;
  /// plan_step: the base moved by (forward, left, turn) while the legs step LH, LF, RH, RF.
  struct PlanStep {
    double forward_m = 0.0, left_m = 0.0, turn_deg = 0.0;
    int cycles = 1;
    double clearance_m = 0.15;
    double start_delay_s = 1.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(forward_m).in(-5.0, 5.0).optional());
      a(WALKEX_FIELD(left_m).in(-5.0, 5.0).optional());
      a(WALKEX_FIELD(turn_deg).in(-90.0, 90.0).optional());
      a(WALKEX_FIELD(cycles).in(1, 10).optional().doc("step cycles, each leg once per cycle"));
      a(WALKEX_FIELD(clearance_m).in(0.0, 1.0).optional().doc("a swinging wheel over the ground"));
      a(WALKEX_FIELD(start_delay_s).in(0.0, 1e4).optional().doc("standing before the plan"));
    }
  } plan_step;

  bool planned() const { return type == Type::kPlanDrive || type == Type::kPlanStep; }

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(type));
    a.inlined(type == Type::kPostureSine, "type: posture_sine", posture_sine);
    a.inlined(type == Type::kDriveStraight || type == Type::kDriveArc,
              "type: drive_straight, drive_arc", drive);
    a.inlined(type == Type::kDriveArc, "type: drive_arc", arc);
    a.inlined(type == Type::kPlanDrive, "type: plan_drive", plan_drive);
    a.inlined(type == Type::kPlanStep, "type: plan_step", plan_step);
  }
  void validate(const config::Validation& v) const {
    if (type == Type::kDriveArc) arc.validate(v);
  }
};

struct Scenario {
  std::string source;
  std::string name;          ///< the file's stem
  std::string terrain_path;  ///< `terrain` resolved against the scenario's folder
  std::string terrain;       ///< the terrain spec's path as the file gives it
  /// Values over the terrain spec's (`--set terrain.…`): World reads the spec with them.
  std::vector<config::Override> terrain_overrides;
  std::uint64_t seed = 1;
  double duration_s = 10.0;    ///< with `auto`, set once the reference is known (run_command.cpp)
  bool duration_auto = false;  ///< `duration_s: auto`: the reference's end plus settle_s
  double settle_s = 3.0;
  double control_rate_hz = 100.0;
  /// Where the machine is set down and settles: the base's ground position and heading.
  struct Start {
    double x_m = 0.0, y_m = 0.0, yaw_deg = 0.0;
    int line = 0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(x_m).in(-1e4, 1e4).optional());
      a(WALKEX_FIELD(y_m).in(-1e4, 1e4).optional());
      a(WALKEX_FIELD(yaw_deg)
            .in(-180.0, 180.0)
            .optional()
            .doc("heading, counter-clockwise from +x"));
    }
  } start;
  ScenarioReference reference;
  /// Sensor faults the twin injects (the estimator's checks): a GNSS outage, one outlier fix.
  struct SensorFaults {
    struct Outage {
      double start_s = -1.0, duration_s = 0.0;  ///< start < 0: none
      template <class A>
      void serialize(A& a) {
        a(WALKEX_FIELD(start_s).in(0.0, 1e6));
        a(WALKEX_FIELD(duration_s).in(0.0, 1e6));
      }
    } gnss_outage;
    struct Outlier {
      double at_s = -1.0;     ///< < 0: none
      double offset_m = 2.0;  ///< the first fix at or after at_s is off by this along x
      template <class A>
      void serialize(A& a) {
        a(WALKEX_FIELD(at_s).in(0.0, 1e6));
        a(WALKEX_FIELD(offset_m).in(-1e3, 1e3).doc("along x"));
      }
    } gnss_outlier;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(gnss_outage).optional().doc("no fixes from start_s for duration_s"));
      a(WALKEX_FIELD(gnss_outlier).optional().doc("one fix off by offset_m"));
    }
  } sensor_faults;
  /// The twin's faults at their times (scenario_faults.hpp).
  std::vector<TimedFault> faults;
  /// metric name → the values that pass
  std::map<std::string, PassLimit> pass;
  /// A stall's controlled hold (ReferenceClock::holding) is an end that passes: the reference
  /// need not finish (its pass limits still apply). Otherwise a stalled run fails.
  bool accept_stall = false;
  /// The controller that runs it (wbc, joint-pd); "" → `walkex run --controller`'s default.
  std::string controller;
  /// A controller.yaml / planner.yaml of its own, relative to this file ("" → the assets'); a
  /// sweep's flattened sample names the copies its overrides were applied to.
  std::string controller_config, planner_config;
  std::string controller_config_path, planner_config_path;  ///< resolved against its folder
  /// What the controller assumes, over its controller.yaml: key path → value
  /// (`contact.friction_coefficient: 0.4`), read and checked as controller.yaml's own.
  std::map<std::string, std::string> controller_overrides;
  /// The twin's machine where it is not the nominal one (the controller's, estimator's and
  /// planner's): twin/twin_variation.hpp.
  twin::TwinVariation twin;

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(terrain).doc("the terrain spec, relative to this file"));
    a(WALKEX_FIELD(seed).in(0, 1e15).optional().doc("terrain, sensor noise and faults"));
    a(WALKEX_FIELD(duration_s)
          .in(0.01, 1e5)
          .orAuto(duration_auto)
          .doc("auto: until the reference has ended, then settle_s"));
    a(WALKEX_FIELD(settle_s).in(0.0, 1e4).optional().doc("with duration_s: auto"));
    a(WALKEX_FIELD(control_rate_hz).in(1, 1000).optional());
    a(WALKEX_FIELD(start).optional().doc(
        "where the machine is set down (default: the origin, +x)"));
    a(WALKEX_FIELD(reference));
    a(WALKEX_FIELD(sensor_faults).optional());
    a(WALKEX_FIELD(faults).optional().doc("the twin's faults at their times"));
    a(WALKEX_FIELD(pass).optional().doc("metric → the largest value that passes, or {min, max}"));
    a(WALKEX_FIELD(accept_stall)
          .optional()
          .doc("a stall's controlled hold passes (the reference need not finish)"));
    a(WALKEX_FIELD(controller)
          .optional()
          .oneOf(kControllers)
          .doc("the controller (walkex run --controller overrides it; default wbc)"));
    a(WALKEX_FIELD(controller_config)
          .optional()
          .doc("a controller.yaml, relative to this file (default: the assets')"));
    a(WALKEX_FIELD(planner_config)
          .optional()
          .doc("a planner.yaml, relative to this file (default: the assets')"));
    a(WALKEX_FIELD(controller_overrides)
          .optional()
          .doc("controller.yaml key path → value: what the controller assumes"));
    a(WALKEX_FIELD(twin).optional().doc("the twin's machine, where it is not the nominal one"));
  }
  void validate(const config::Validation& v) const {
    using T = ScenarioReference::Type;
    v.require(!duration_auto || (reference.type != T::kStand && reference.type != T::kPostureSine),
              "duration_s", "expected a number: a stand or posture sine has no end of its own");
  }
  static constexpr const char* kControllers[] = {"wbc", "joint-pd"};
};

/// `overrides` (`walkex run --set`): values over the file's; those under `terrain.` go to its
/// terrain spec (Scenario::terrain_overrides), the others to the scenario. The files it names
/// (terrain, controller_config, planner_config, twin.urdf, twin.machine) must exist: else a
/// ConfigError naming the scenario's line and key.
Scenario loadScenario(const std::string& path, const std::vector<config::Override>& overrides = {});
/// The same from the file's text; `path` names it and anchors its relative paths.
Scenario parseScenario(const std::string& text, const std::string& path,
                       const std::vector<config::Override>& overrides = {});
/// A scenario file, or a name in assets/scenarios ("drive_over_bump"); invalid_argument naming
/// `option` where it is neither.
std::string resolveScenario(const std::string& name, const std::string& option);

/// The scenario's scripted reference (stand, posture_sine, drive_straight, drive_arc) from the
/// configuration q0 the machine stands in, at the base heading `heading` (rad: the one asked for,
/// e.g. the scenario's start yaw; NaN: q0's, as the field takes the machine where it stands).
/// Throws for planned maneuvers (plan_drive, plan_step: those come from the planner).
interface::Reference scriptedReference(const model::Model& model, const Scenario& s,
                                       const Eigen::VectorXd& q0,
                                       double heading = std::numeric_limits<double>::quiet_NaN());

}  // namespace walkex::harness

namespace walkex::config {

template <>
struct EnumWords<harness::ScenarioReference::Type> {
  using T = harness::ScenarioReference::Type;
  static constexpr std::pair<T, const char*> kWords[] = {{T::kStand, "stand"},
                                                         {T::kPostureSine, "posture_sine"},
                                                         {T::kDriveStraight, "drive_straight"},
                                                         {T::kDriveArc, "drive_arc"},
                                                         {T::kPlanDrive, "plan_drive"},
                                                         {T::kPlanStep, "plan_step"}};
};

}  // namespace walkex::config
