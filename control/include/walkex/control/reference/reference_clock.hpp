// The reference's clock: it runs at the plan's own pace while the machine keeps up, and slows
// down while the base falls behind — the controller's answer to ground the plan did not know,
// where the wheels cannot push the base at the plan's speed (soft clay: docs/plan-decisions.md).
//
// Each tick the reference is sampled at the clock's time τ; with e how far the estimated base is
// behind that point's base, the pace is
//   s = 1 − (1 − s_min)·smoothstep((e − e0) / span),
// e measured along the plan's direction of motion (e·v / max(|v|, v_dir), v the plan's base
// velocity), plus what the error across that motion (|e × v| / max(|v|, v_dir)) exceeds
// across_from_m, rate-limited, and every rate of the point (base twist, joint rates, wheel and
// shovel velocities) is scaled by s, so the point stays consistent with a plan played slower; τ
// then advances by s·dt. A base that makes no progress along the plan for `patience_s` while paced
// is held by something that waiting does not cure (a leg at its joint limit, wheels pushing against
// each other on three legs): the clock then returns to the plan's pace until the base is back
// within e0.
// With limb_lever_m > 0 a swinging leg's joints are waited for too: each joint's lag along its
// planned motion, times the lever, is a lag like the base's (the largest counts, and its progress
// is the one the stall guard looks at, a new contact phase re-arming the guard). A swing that ends
// short of its touch-down point leaves the next stance with a wheel where the plan has none
// (docs/plan-decisions.md).
// A stall that waiting does not cure — the base hold_lag_m behind the plan along its motion and
// making no progress along it (slower than stall_speed_mps), or hold_lag_max_m behind it whatever
// its progress, or hold_across_m off it across, for hold_after_s (wheels spinning at a step, the
// machine sliding down a slope in clay) — ends in a hold: the clock stops, and every later point is
// the plan's point of that moment moved rigidly (in the plane, about the vertical) to where the
// base then stands and heads, with every rate zero. The machine stands where it got to instead of
// chasing a plan it cannot follow; holding() reports it, and the run's status says `stalled`. The
// plans are quasi-static (static stability, slow rates), so a plan played slower stays feasible:
// every limit on a rate is met with more room. ReferencePoint::pace carries s, so that a loop that
// needs the plan's own speed — the wheel drives' dead-band push — can get it back.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "walkex/control/reference/pace_config.hpp"
#include "walkex/interface/reference.hpp"

namespace walkex::control {

class ReferenceClock {
 public:
  /// The clock starts at `t0` (the run's time at its first tick). `model` names the legs' joints
  /// (needed when config.limb_lever_m > 0).
  ReferenceClock(const interface::Reference& reference, PaceConfig config, double t0,
                 const model::Model* model = nullptr);

  /// The point at the clock's time, unscaled (what the estimator needs before the state is known).
  void sample(interface::ReferencePoint& out) const;
  /// From the estimated base position and velocity (I): the pace, `ref` (sampled by `sample`)
  /// scaled by it and stamped with the controller's time `now`; then the clock advances by pace·dt.
  /// `joint_position`, `joint_velocity`: measured, indexed like Model::joints() (NaN without an
  /// encoder); read only for swinging legs when limb_lever_m > 0, and may then be empty otherwise.
  /// `base_yaw`: the base's measured heading (rad), where a hold turns the held point to (NaN:
  /// the plan's heading).
  void pace(const Eigen::Vector3d& base_position, const Eigen::Vector3d& base_velocity,
            const Eigen::VectorXd& joint_position, const Eigen::VectorXd& joint_velocity,
            double now, double dt, interface::ReferencePoint& ref,
            double base_yaw = std::numeric_limits<double>::quiet_NaN());

  /// The wheel hubs' velocities (I, m/s), for the next pace(): a stall's progress is then the
  /// slowest stance hub's along the plan, not the base's alone (at a step the front wheels stop
  /// while the base still creeps on, its legs swinging back). Not set: the base's.
  void setHubVelocities(const std::array<Eigen::Vector3d, interface::kLegs>& v) {
    hub_velocity_ = v;
    hubs_known_ = true;
  }

  double time() const { return tau_; }
  /// The plan's time has reached the reference's end.
  bool finished() const { return reference_.ended(tau_); }
  /// A stall has stopped the clock: the reference holds where the machine stood (see above).
  bool holding() const { return holding_; }
  /// The controller's time the hold began (NaN: none).
  double holdStart() const { return hold_start_; }

 private:
  double paceFor(double error) const;
  /// The held point: `ref` (the plan's at the hold) moved by the hold's planar transform, at rest.
  void hold(interface::ReferencePoint& ref) const;
  struct LimbJoint {
    int joint, q_index, u_index;  ///< in Model::joints(), q, u
    double rate = 0.0;            ///< its measured velocity, low-passed: the encoders' is noisy
  };
  /// s: the limbs' and the base's progress is their rate over about this long, so that noise
  /// does not keep resetting the stall guard for a joint that does not get anywhere, nor hold a
  /// base that creeps along.
  static constexpr double kProgressFilterS = 0.5;

  const interface::Reference& reference_;
  PaceConfig c_;
  double tau_, pace_ = 1.0;
  double stalled_s_ =
      0.0;  ///< how long what is waited for (the base, or a limb) has not moved along the plan
  double off_plan_s_ = 0.0;  ///< how long the base has been beyond the hold thresholds
  double progress_ = 0.0;    ///< m/s: the base's and stance hubs' slowest speed along the plan,
                             ///< low-passed
  std::array<Eigen::Vector3d, interface::kLegs> hub_velocity_{};
  bool hubs_known_ = false;
  bool holding_ = false;
  double hold_start_ = std::numeric_limits<double>::quiet_NaN();
  double hold_turn_ = 0.0;  ///< the hold's transform: a turn by this about pivot, then to target
  Eigen::Vector2d hold_pivot_ = Eigen::Vector2d::Zero(), hold_target_ = Eigen::Vector2d::Zero();
  bool gave_up_ = false;  ///< stalled too long: the plan's own pace until it catches up (or, with
                          ///< limbs, a new contact phase)
  std::array<bool, interface::kLegs> last_stance_{true, true, true, true};
  std::array<std::vector<LimbJoint>, interface::kLegs>
      limbs_;  ///< per leg its joints with encoders
};

}  // namespace walkex::control
