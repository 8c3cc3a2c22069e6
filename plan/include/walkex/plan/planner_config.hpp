// planner.yaml: the transcription, the limits, the cost weights and Ipopt's options of the
// whole-body planner. Each struct mirrors one map of the file (field = key, config/field.hpp);
// `walkex config-keys planner` lists them with units, ranges and defaults.
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "walkex/common/config/field.hpp"
#include "walkex/plan/nlp/ipopt_solver.hpp"

namespace walkex::plan {

/// The planner's constraint sets, by name (ipopt.hessian_without and hessian_multiplier_floors
/// can name them).
inline constexpr std::array<const char*, 8> kConstraintSets = {
    "wheel_contact", "wheel_rolling", "support_polygon", "base_clearance",
    "shovel_speed",  "joint_limits",  "self_collision",  "body_clearance"};
/// What PlannerConfig::leave_out can name: a constraint set, or "side_slip", the rolling rows
/// along the axle (the spin rows stay).
inline constexpr std::array<const char*, kConstraintSets.size() + 1> kLeaveOut = [] {
  std::array<const char*, kConstraintSets.size() + 1> names{};
  for (std::size_t i = 0; i < kConstraintSets.size(); ++i) names[i] = kConstraintSets[i];
  names.back() = "side_slip";
  return names;
}();

/// A choice made per maneuver (planner.yaml `{drive: …, step: …}`).
template <class T>
struct PerManeuver {
  T drive{}, step{};
  const T& of(bool stepping) const { return stepping ? step : drive; }
};

struct Transcription {
  double intervals_per_s = 1.0;  ///< collocation intervals per second of plan
  int points_per_interval = 2;   ///< constraint points per interval: the node and interior ones
  double drive_speed_mps = 0.5;  ///< sets a drive's duration from its distance
  double min_duration_s = 4.0;
  /// Joint-limit rows at the nodes too, where they repeat the variable bounds (JointLimitsAlong),
  /// per maneuver: without them the drive solves in fewer iterations; the stepping plans reached
  /// without them tracked worse (docs/plan-decisions.md). Both true when planner.yaml does not say.
  struct RowsAtNodes : PerManeuver<bool> {
    RowsAtNodes() : PerManeuver<bool>{true, true} {}
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(drive).optional());
      a(WALKEX_FIELD(step).optional());
    }
  } joint_limit_rows_at_nodes;
  /// A cold solve first replaces its straight-line guess by the solution of the problem's QP at
  /// it (nlp/local_qp.hpp), this many times, per maneuver (0: not at all, the default).
  struct QpSteps : PerManeuver<int> {
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(drive).in(0, 20).optional());
      a(WALKEX_FIELD(step).in(0, 20).optional());
    }
  } first_guess_qp_steps;
  /// With QP steps, the solve starts from the last QP's multipliers too: a primal-dual start at
  /// barrier parameter `mu`, the point and multipliers pushed `push` inside their bounds (Ipopt's
  /// warm_start_*). Absent: from the QP's primal solution alone (docs/plan-decisions.md "The QP
  /// first guess's multipliers").
  struct QpMultipliers {
    double mu = 1e-3, push = 1e-3;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(mu).in(1e-14, 1e3).optional().doc("barrier parameter to start from"));
      a(WALKEX_FIELD(push).in(1e-14, 0.5).optional().doc("pushed this far inside the bounds"));
    }
  };
  std::optional<QpMultipliers> first_guess_qp_multipliers;

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(intervals_per_s)
          .in(0.1, 100.0)
          .units("1/s")
          .doc("collocation intervals per second of plan"));
    a(WALKEX_FIELD(points_per_interval).in(1, 20).doc("constraint points per interval"));
    a(WALKEX_FIELD(drive_speed_mps)
          .in(0.01, 10.0)
          .doc("sets a drive's duration from its distance"));
    a(WALKEX_FIELD(min_duration_s).in(0.1, 1e4));
    a(WALKEX_FIELD(joint_limit_rows_at_nodes)
          .optional()
          .doc("joint-limit rows at the nodes too, per maneuver"));
    a(WALKEX_FIELD(first_guess_qp_steps).optional().doc("QP steps before a cold solve"));
    a(WALKEX_FIELD(first_guess_qp_multipliers)
          .optional()
          .doc("present: start from the last QP's multipliers"));
  }
};

struct Limits {
  double stability_margin_m = 0.3;      ///< inside the support polygon
  double joint_limit_margin = 0.005;    ///< rad (m): inside the joint limits (the cubic overshoots)
  double base_roll_pitch_deg = 5.0;     ///< eq. 2
  double base_angular_rate_dps = 10.0;  ///< eq. 2 (on the rpy rates)
  double shovel_speed_mps = 0.5;        ///< eq. 3
  double swing_clearance_inset_s = 0.5;  ///< into a swing from which the clearance holds
  /// Arm to body and front legs (the NLP's sphere covers; plans are checked with FCL).
  double self_collision_min_distance_m = 0.2;
  bool self_collision_constraint = true;  ///< false: the NLP leaves it out (plans still checked)
  double self_collision_sphere_cell_m = 0.3;  ///< the sphere covers' cell size
  double self_collision_softness_m = 0.005;   ///< 1/k of the smooth minimum (constraints.hpp)
  double min_base_height_m = 0.0;  ///< the base's origin above the map under it (0: no row)
  /// The body's, the cabin's and the arm's shapes above the map (BodyClearance; 0: no row).
  double body_clearance_m = 0.15;

  double baseRollPitchMax() const { return base_roll_pitch_deg * M_PI / 180.0; }      ///< rad
  double baseAngularRateMax() const { return base_angular_rate_dps * M_PI / 180.0; }  ///< rad/s

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(stability_margin_m).in(-10.0, 10.0).doc("CoM inside the support polygon"));
    a(WALKEX_FIELD(joint_limit_margin)
          .in(0.0, 0.5)
          .units("rad or m")
          .doc("inside the joint limits"));
    a(WALKEX_FIELD(base_roll_pitch_deg).in(0.0, 90.0).doc("eq. 2"));
    a(WALKEX_FIELD(base_angular_rate_dps).in(0.0, 360.0).doc("eq. 2, on the rpy rates"));
    a(WALKEX_FIELD(shovel_speed_mps).in(0.0, 100.0).doc("eq. 3"));
    a(WALKEX_FIELD(swing_clearance_inset_s)
          .in(0.0, 10.0)
          .doc("a stepping wheel is at its clearance from this far into its swing"));
    a(WALKEX_FIELD(self_collision_min_distance_m)
          .in(0.0, 10.0)
          .doc("the arm's outer links from the body and front legs"));
    a(WALKEX_FIELD(self_collision_constraint).doc("in the NLP, on sphere covers"));
    a(WALKEX_FIELD(self_collision_sphere_cell_m).in(0.05, 2.0).doc("the covers' cell size"));
    a(WALKEX_FIELD(self_collision_softness_m)
          .in(0.001, 1.0)
          .doc("1/k of the smooth minimum over the sphere pairs"));
    a(WALKEX_FIELD(min_base_height_m)
          .in(0.0, 10.0)
          .optional()
          .doc("the base's origin above the map (0: no row)"));
    a(WALKEX_FIELD(body_clearance_m)
          .in(0.0, 10.0)
          .optional()
          .doc("the body's, cabin's and arm's shapes above the map (0: no row)"));
  }
};

struct Weights {
  double terminal_posture = 10.0, wheel_speed_difference = 10.0, smoothness_base = 1.0,
         smoothness_base_rotation = 10.0, smoothness_joints = 0.1, smoothness_wheels = 0.01,
         arm_effort = 1.0, base_attitude = 100.0;
  /// Σ (wheel spin rate)² dt while stepping (RateEffort "wheel_rolling"; 0: none, the default)
  double wheel_rolling_step = 0.0;
  /// Σ (z − z_start)² dt while stepping (BaseHold "base_height"; 0: none, the default)
  double base_height_step = 0.0;
  double base_height_drive = 0.0;  ///< drives: Σ (z − h(x, y) − c_start)² dt (BaseHeightOverMap)

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(terminal_posture).in(0.0, 1e9).doc("eq. 4, per joint"));
    a(WALKEX_FIELD(wheel_speed_difference).in(0.0, 1e9).doc("eq. 5: LF/RF and LH/RH"));
    a(WALKEX_FIELD(smoothness_base).in(0.0, 1e9).doc("∫ ẍ² dt of the base position"));
    a(WALKEX_FIELD(smoothness_base_rotation).in(0.0, 1e9).doc("… of roll, pitch, yaw"));
    a(WALKEX_FIELD(smoothness_joints).in(0.0, 1e9));
    a(WALKEX_FIELD(smoothness_wheels).in(0.0, 1e9));
    a(WALKEX_FIELD(arm_effort).in(0.0, 1e9).doc("Σ (arm joint rate)² dt"));
    a(WALKEX_FIELD(base_attitude).in(0.0, 1e9).doc("Σ (roll² + pitch²) dt"));
    a(WALKEX_FIELD(wheel_rolling_step)
          .in(0.0, 1e9)
          .optional()
          .doc("stepping: Σ (wheel spin rate)² dt"));
    a(WALKEX_FIELD(base_height_step).in(0.0, 1e9).optional().doc("stepping: Σ (z − z_start)² dt"));
    a(WALKEX_FIELD(base_height_drive)
          .in(0.0, 1e9)
          .optional()
          .doc("drives: Σ (z − h(x, y) − its start value)² dt"));
  }
};

/// The algorithm's choices, shared (in the ipopt map) or per maneuver (ipopt.drive, ipopt.step,
/// over the shared ones); absent: Ipopt's or the NLP layer's default (nlp::IpoptOptions).
struct AlgorithmChoices {
  std::optional<std::string> linear_solver, mumps_ordering, jacobian_regularization,
      limited_memory_aug_solver, mu_oracle, alpha_for_y;
  std::optional<int> newton_after;
  /// Ipopt's inertia correction with an exact Hessian (IpoptOptions::hessian_perturbation_*).
  struct NewtonRegularization {
    std::optional<double> first, increase, carry_until;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(first).in(1e-20, 1e6).optional().doc("δ_x tried first"));
      a(WALKEX_FIELD(increase).in(1.01, 1e3).optional().doc("factor between trials"));
      a(WALKEX_FIELD(carry_until)
            .in(0.0, 1e6)
            .optional()
            .doc("μ until which the last δ_x is carried over"));
    }
  } newton_regularization;
  std::optional<std::vector<std::string>> hessian_without;
  std::optional<std::map<std::string, double>> hessian_multiplier_floors;

  void applyTo(nlp::IpoptOptions& o) const;

  template <class A>
  void serialize(A& a) {
    static constexpr const char* kLinear[] = {"mumps", "normal-equations"};
    static constexpr auto kOrderings = [] {
      std::array<const char*, nlp::kMumpsOrderings.size()> names{};
      for (std::size_t i = 0; i < names.size(); ++i) names[i] = nlp::kMumpsOrderings[i].first;
      return names;
    }();
    static constexpr const char* kJacobian[] = {"always", "when-singular"};
    static constexpr const char* kAug[] = {"sherman-morrison", "extended"};
    static constexpr const char* kOracle[] = {"quality-function", "loqo", "probing"};
    static constexpr const char* kAlphaY[] = {
        "primal", "full", "min-dual-infeas", "bound-mult", "min", "max", "safer-min-dual-infeas"};
    a(WALKEX_FIELD(linear_solver).oneOf(kLinear).optional());
    a(WALKEX_FIELD(mumps_ordering).oneOf(kOrderings).optional());
    a(WALKEX_FIELD(jacobian_regularization).oneOf(kJacobian).optional());
    a(WALKEX_FIELD(limited_memory_aug_solver).oneOf(kAug).optional());
    a(WALKEX_FIELD(mu_oracle).oneOf(kOracle).optional());
    a(WALKEX_FIELD(alpha_for_y).oneOf(kAlphaY).optional());
    a(WALKEX_FIELD(newton_after)
          .in(0, 1e6)
          .optional()
          .doc("limited-memory iterations before the Newton finish (0: off)"));
    a(WALKEX_FIELD(newton_regularization).optional());
    a(WALKEX_FIELD(hessian_without)
          .oneOf(kConstraintSets)
          .optional()
          .doc("constraint sets whose curvature the exact Hessian leaves out"));
    a(WALKEX_FIELD(hessian_multiplier_floors)
          .oneOf(kConstraintSets)
          .in(0.0, 1e6)
          .optional()
          .doc("a constraint set's own multiplier floor"));
  }
};

/// planner.yaml's ipopt map: Ipopt's options by their own names, the shared algorithm choices,
/// and the per-maneuver ones.
struct IpoptSection {
  double tol = 1e-6, constr_viol_tol = 1e-6;
  int max_iter = 500;
  double acceptable_tol = 1e-6, acceptable_constr_viol_tol = 1e-6;
  int acceptable_iter = 15;
  double acceptable_obj_change_tol = 1e20;
  std::string mu_strategy = "adaptive";
  std::optional<std::string> hessian;
  std::optional<double> hessian_multiplier_floor, warm_start_mu, warm_start_push;
  std::optional<int> min_refinement_steps, print_level;
  AlgorithmChoices shared;
  AlgorithmChoices drive, step;

  /// The solver's options shared by the maneuvers: the NLP layer's defaults, these, the shared
  /// choices.
  nlp::IpoptOptions common() const;
  /// …and over them one maneuver's own choices.
  nlp::IpoptOptions options(bool stepping) const;

  template <class A>
  void serialize(A& a) {
    static constexpr const char* kMu[] = {"adaptive", "monotone"};
    static constexpr const char* kHessian[] = {"limited-memory", "cost", "exact"};
    a(WALKEX_FIELD(tol).in(1e-14, 1.0));
    a(WALKEX_FIELD(constr_viol_tol).in(1e-14, 1.0));
    a(WALKEX_FIELD(max_iter).in(0, 1e6));
    a(WALKEX_FIELD(acceptable_tol).in(1e-14, 1e3));
    a(WALKEX_FIELD(acceptable_constr_viol_tol).in(1e-14, 1.0));
    a(WALKEX_FIELD(acceptable_iter).in(0, 1e6));
    a(WALKEX_FIELD(acceptable_obj_change_tol).in(1e-14, 1e20));
    a(WALKEX_FIELD(mu_strategy).oneOf(kMu));
    a(WALKEX_FIELD(hessian).oneOf(kHessian).optional().doc(
        "the Lagrangian's (exact), the costs' alone (cost), or L-BFGS (limited-memory)"));
    a(WALKEX_FIELD(hessian_multiplier_floor).in(0.0, 1e6).optional());
    a(WALKEX_FIELD(warm_start_mu).in(1e-14, 1e3).optional());
    a(WALKEX_FIELD(warm_start_push).in(1e-14, 0.5).optional());
    a(WALKEX_FIELD(min_refinement_steps).in(0, 100).optional());
    a(WALKEX_FIELD(print_level).in(0, 12).optional());
    a.inlined(true, "", shared);
    a(WALKEX_FIELD(drive).optional().doc("the drive's own choices"));
    a(WALKEX_FIELD(step).optional().doc("the stepping plans' own choices"));
  }
};

struct PlannerConfig {
  std::string source;
  Transcription transcription;
  Limits limits;
  Weights weights;
  IpoptSection ipopt;
  /// m; 0: the model's wheelRadius() (the Planner fills it in). Not a key: the URDF says it.
  double wheel_radius = 0.0;
  /// Constraints left out of the problem, by name (kLeaveOut): a diagnosis of which rows cost a
  /// solve its iterations (docs/plan-decisions.md "What the iterations are"), never set by
  /// planner.yaml
  /// (`walkex plan --leave-out`). A plan solved without them breaks them: not one to run.
  std::vector<std::string> leave_out;

  nlp::IpoptOptions ipoptFor(bool stepping) const { return ipopt.options(stepping); }

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(transcription));
    a(WALKEX_FIELD(limits));
    a(WALKEX_FIELD(weights));
    a(WALKEX_FIELD(ipopt));
  }
};

/// Parses planner.yaml text; `source` names it in errors (ConfigError: file, line, field).
PlannerConfig parsePlannerConfig(const std::string& yaml_text, const std::string& source,
                                 const std::vector<config::Override>& overrides = {});
PlannerConfig loadPlannerConfig(const std::string& path,
                                const std::vector<config::Override>& overrides = {});
std::string defaultPlannerPath();  ///< assets/plan/planner.yaml

}  // namespace walkex::plan
