# Whole-body controller of HEAP: task priorities (the paper's Table I) and gains.
#
# Priorities: 1 is highest. Tasks with the same number form one level of the hierarchical QP
# and are traded off by least squares; a lower level works only in the nullspace of the
# equality tasks above it, and the inequalities above stay hard. The physical consistency
# (equations of motion, rolling contact, limits, friction) must stay at level 1.
priorities:
  physics: 1                 # floating-base EoM, rolling constraint, swing forces zero; limits, friction pyramid
  base_roll_pitch_height: 2  # eq. 9–10
  base_yaw_xy: 3             # eq. 12–14 (base part)
  wheel_yaw: 3               # stance-wheel heading
  wheel_xy: 3                # eq. 11, projected on the wheel's e_x and e_y
  swing: 4                   # the shovel, and a lifted wheel's hub (shovel position gains)
  regularization: 5          # joint accelerations and contact forces

# Gains are natural frequencies (rad/s) and damping ratios of the task-space error dynamics
# ë + 2ζω ė + ω² e = 0. The torque joints reach the machine through a 30 ms dead time and a
# 50 ms pressure lag: ω ≈ 2–3 rad/s is what that loop carries with margin.
base:
  # Roll/pitch integral 0.25 (2.0, then 0.5): while a paced plan stands on four wheels in the clay
  # the integral rocks the body. At 2.0 roll swung ±8–10° with a period of about 4 s (the body
  # touched the ground in sideways stepping). At 0.5 one plan still rocked it ±3.4° at 1 Hz on
  # spinning wheels: 5.2–6.5 cm over three seeds, and the state estimate sank 0.3 m with it until
  # the estimator's GNSS lock-out release (docs/estimation.md). At 0.25 that plan tracks at
  # 3.6–3.9 cm, and the largest roll over 36 mud stepping runs of 12 plans is 1.9° (4.4° at 0.5);
  # their median roll is unchanged (docs/wbc.md).
  # ω 5 (was 4): with the twin's wheels meeting a bump's face ahead of them (docs/twin.md, the rim
  # rays) the bump's attitude error rose 0.97 → 1.15° (joint-pd: 2.15°); at 5 it is 0.89°. The
  # attitude error of the other shipped scenarios fell or held (mud stepping, seeds 1–3: 0.76–0.98°
  # against 1.01–1.21°) but posture_sine's (0.49 → 0.51°). x-y RMS moved ≤ 0.2 cm where the run
  # completes (the mud turn at seed 2: 4.2 → 3.4 cm), not so where it is held or stands on a slope:
  # clay side slope 48.4 → 52.1 cm, firm step 23.6 → 20.9 cm, standing on 15° 1.7 → 3.4 cm,
  # whose drift was 7.0 / 8.6 / 11.4 cm at seeds 1–3 and is 9.8 / 10.0 / 9.2 cm (docs/wbc.md).
  roll_pitch: {omega: 5.0, zeta: 1.0, integral: 0.25}
  height: {omega: 4.0, zeta: 1.0, integral: 2.0}
  # 2.0 (was 1.5): with the swinging legs on their plans (flow_compensation, below) the base is
  # what is left behind in the clay: the mud step turn 5.8 → 5.0 cm, 4.7 with the clock waiting
  # for the limbs (docs/plan-decisions.md).
  xy: {omega: 2.0, zeta: 1.0}
  yaw: {omega: 2.0, zeta: 1.0}
  # The base's origin at least this above its stance wheels' mean contact height. The sideways
  # plans lower the body to 0.40 m; with the wheels sunk in the clay and the machine rocking as a
  # wheel lifts, the body touched the ground in 2 of 6 runs of sideways stepping in mud (three
  # seeds, two solves of its plan), none at 0.50 or 0.52; it never acts at 0.48, and at 0.55 it
  # costs tracking (sideways in mud 4.4 → 5.3 cm). Elsewhere it does not act (docs/wbc.md).
  min_clearance_m: 0.52
wheels:
  xy: {omega: 1.5, zeta: 1.0}
  yaw: {omega: 2.0, zeta: 1.0}
  normal_damping: 5.0        # 1/s: damps the contact point's normal velocity (drift of the rolling constraint)
  # Eq. 12–14: steer towards the planned wheel position while rolling, K_pe δ (rad/s²), K_pe
  # rising linearly with the planned wheel spin to `gain` at `full_speed` (rad/s), 0 at standstill.
  pursuit: {gain: 2.0, full_speed: 1.0}
shovel:
  position: {omega: 2.0, zeta: 1.0}
  orientation: {omega: 2.0, zeta: 1.0}

contact:
  # At most the ground soil's tan φ (`walkex run` lowers it to that: firm ground's 28° gives 0.53);
  # below it, margin for the unknown patch.
  friction_coefficient: 0.5
  min_normal_force: 3000.0   # N: a stance wheel keeps at least this
  # The pyramids about the plane through the stance wheels' centres, not +z: the 10° clay side
  # slope slid 1.38 m instead of 1.96 m, standing on 15° drifted 6.7 cm instead of 7.5 cm (seed 1,
  # as shipped; with the start's plane fitted by GroundNormal::fit since, 6.3 cm).
  normal_from_stance: true
  normal_filter_s: 0.2
  max_normal_tilt_deg: 35.0
limits:
  horizon_s: 0.2             # joint limits enforced as accelerations that stop within this time

regularization:
  acceleration_weight: 1.0   # on u̇ (rad/s², m/s²)
  force_weight: 1.0          # on λ/W (W: the machine's weight): 1 rad/s² ~ 143 kN

# Impedance on the stance legs' torque joints (Section III-C): τ += K (q_ref − q) + D (q̇_ref − q̇),
# with K = ω² I_j and D = 2ζω I_j, I_j the joint's lightest inertia 1/(M⁻¹)_jj; on the joints that
# hold the wheel in the ground plane (HAA, STEER) at least K = stiffness_per_effort · effort limit
# and D = K · damping_time_s. ω² I_j alone is ≈ 2.5 kN·m/rad on HAA: in mud the bump's drag swung
# the LF leg back by 0.7 rad. HFE stays soft: the leg gives up height over a bump.
impedance:
  omega: 3.0
  zeta: 1.0
  # Floors per joint-name suffix, in effort limit per radian: HAA 1/rad → 150 kN·m/rad, STEER
  # 1/rad → 40 kN·m/rad (4/rad on STEER was tried for the arc: no better, and mud worse).
  stiffness_per_effort: {HAA: 1.0, STEER: 1.0}
  damping_time_s: 0.1

# Seal friction fed forward along the planned joint velocity, τ += F tanh(q̇_ref / velocity):
# the cylinders' Coulomb friction as identified on the machine (a breakaway test per joint). The
# base tasks' feedback would otherwise need a ≈ 5 cm height error before the legs move.
friction_feedforward:
  legs: 3000.0               # N·m
  arm: 4000.0                # N·m (N on TELE)
  velocity: 0.005            # rad/s
  # The cylinders' viscous friction, per joint-name suffix, fed forward as b·q̇_ref (identified
  # like the Coulomb level: a velocity sweep per joint). N·m·s/rad (N·s/m on TELE).
  viscous: {HAA: 8000.0, HFE: 8000.0, STEER: 8000.0, BOOM: 10000.0, DIPPER: 10000.0, TELE: 20000.0, EE_PITCH: 2000.0}

# The valves' pressure drop (flow_compensation.hpp): a pushing cylinder at the joint speed v holds
# only 1 − (v/v_max)² of the pressure asked for; torques along the plan's joint rates are divided
# by that, by at most max_gain. v_max is the joint's velocity limit (its flow-limited speed).
flow_compensation:
  max_gain: 4.0

# Velocity joints (TURN, EE_ROLL, EE_YAW) and swing limbs: q̇ = q̇_ref + gain (q_ref − q).
ik:
  gain: 2.0                  # 1/s
  # A swinging leg's STEER follows its plan at the hubs' level, a radian weighted as this many
  # metres of hub position; with the hub alone the IK turned STEER to make up for a lagging HAA
  # (the hub sits 0.54 m off the steering axis) and wheels landed 7–11° off their heading.
  swing_steer_lever_m: 0.5

# Wheel speed (eq. 16–17): ω = v_ref/r + kp e_w + ki ∫e_w along the rolling direction.
wheel_speed:
  kp: 4.0                    # 1/s (per metre of position error → rad/s: divided by r)
  ki: 1.0                    # 1/s²: the valve map's dead band and shape are unknown: the integral finds them
  integral_limit: 1.0        # m·s: anti-windup clamp on ∫e_w
  # The drive valves' dead band as a commissioning test finds it (fraction of the full command):
  # commands are pushed past it, the push fading below dead_band_width (rad/s) near standstill.
  # Without it the base lagged 6–9 cm behind the plans (docs/wbc.md).
  dead_band: 0.08
  dead_band_width: 0.05
  # No integration while the command would run the rim this much (m/s) ahead of the wheel's
  # ground speed in the direction the integral grows: in clay the traction is at its shear limit
  # and more spin only winds the integral up (the base then lurched once the wheels gripped) and
  # spends the lateral grip. Over 24 mud stepping runs (12 plans of equal cost, two seeds) the
  # x-y RMS median went 5.54 → 4.45 cm, runs above 5 cm 15 → 4, falls 2 → 0 (docs/wbc.md).
  slip_freeze_mps: 0.2
  # Traction control while sliding: where the estimator's ground slip runs across a stance wheel
  # faster than slide_mps, its rim runs at most slip_limit_mps, plus slip_limit_ratio of the
  # planned rim speed, ahead of or behind its ground speed (the estimated hub velocity along the
  # rim). Past that the soil's shear is at its limit in every soil of our tables (Janosi's shear
  # displacement, slip speed × patch length / ground speed, ≫ K): more spin buys no traction and
  # turns the shear along the rim, away from the side load. On the 10° clay side slope the
  # downhill wheels spun at 70 % slip and the machine slid 0.33–0.37 m; limited, 0.25–0.28 m.
  # Limited whether sliding or not, the crab drive in mud lost a centimetre (docs/wbc.md).
  slip_limit_mps: 0.3
  slip_limit_ratio: 0.2
  slide_mps: 0.05

# Lateral-slip compensation (steering_compensation.hpp): a stance wheel rolling under a side load
# creeps sideways at a slip angle; its heading is turned towards its planned track by
# gain · (left error) + the integral (which finds the slip angle), faded in over the planned wheel
# speed up to full_speed_mps, at most max_angle_deg.
steering_compensation:
  gain: 2.0                  # rad/m: 1/(v·gain) = 1 s to close a lateral error at 0.5 m/s
  integral: 1.0              # rad/(m·s): with the gain, ζ ≈ 0.7 at 0.5 m/s
  max_angle_deg: 10.0
  full_speed_mps: 0.2

# The reference clock (docs/plan-decisions.md): while the base is more than error_start_m behind the plan
# along the plan's motion (the error on the planned base velocity, e·v / max(|v|, direction_speed_mps)) the plan
# is played slower, down to min_pace at error_start_m + error_span_m; the pace changes at most
# pace_rate per second. Where the soil cannot carry the plan's pace (three wheels in clay) the
# plan waits for the machine instead of running away from it; a base that does not move along
# the plan (< stall_speed_mps) for patience_s is not waited for, until it is back within
# error_start_m. A swinging leg's joint behind its plan along its motion counts too, its angle
# times limb_lever_m (0: the base alone); a new contact phase re-arms the patience.
reference_pace:
  enabled: true
  # 0.005 (was 0.01): waiting from half a centimetre behind, the mud step turn and sideways
  # stepping in mud stayed under 5 cm at seed 1 and no seed fell (at 0.0075 seed 3 of sideways in
  # mud fell; at 0.003 its seed 1 was 5.1 cm and the mud turn's seed 3 did not finish; docs/plan-decisions.md). The runs last longer: sideways in mud 62 s behind its plan.
  error_start_m: 0.005
  error_span_m: 0.03
  min_pace: 0.05
  # A drive (every wheel on the ground throughout) is not slowed, only held in a stall (below):
  # its wheels roll at the pace, and soft soil's traction needs their slip. Waiting, the mud bump
  # drive crawled at 2–3 cm/s and was held 2.7 m into its 8 m (completes unpaced); at 0.3 it was
  # held at 12 s. The 10° clay side slope slid 0.31 m (0.3) or 0.43 m (0.05) instead of 1.96 m
  # (measured before the pyramids stood on the stance plane): what the clock can do there is the
  # hold's.
  drive_min_pace: 1.0
  pace_rate: 2.0
  direction_speed_mps: 0.15
  stall_speed_mps: 0.02
  patience_s: 2.0
  limb_lever_m: 0.5
  # An error across the plan's motion counts as lag too, beyond this: in clay the base drifted
  # 6–13 cm sideways off the shifts while the clock, seeing it 2–3 cm behind, ran on. With it (and
  # the roll integral above) 23 of 24 mud stepping runs of 12 equal-cost plans stay under 5 cm,
  # median 3.73 cm (4.45 without; docs/wbc.md). The runs take longer.
  across_from_m: 0.02
  # A stall ends in a hold where the machine stands: 0.5 m behind the plan while making no
  # progress (the base and every stance hub slower than stall_speed_mps along the plan), 1 m
  # behind it whatever the progress, or 0.2 m off it sideways, for a second (the passing runs stay
  # within 0.1 m across). On the lag alone the mud bump drive was held while it still crept on at
  # 0.14 m/s; on progress alone, drives crawling at full slip in clay fell metres behind and
  # crept onto bumps at up to 17° (docs/wbc.md).
  hold_lag_m: 0.5
  hold_lag_max_m: 1.0
  hold_across_m: 0.2
  hold_after_s: 1.0

# The joint-pd baseline (no whole-body control): PID on every torque joint around the reference.
joint_pd:
  # 20 rad/s (was 3): at 3 the legs' PD on the lightest inertia gave too little torque to lift the
  # machine, and the baseline fell in posture_sine, drive_arc_flat and plan_drive_crab; at 20 those
  # complete (15: posture_sine roll error RMS 0.48° > 0.3°; 30: stand_flat rocks, pitch 0.98°,
  # drift 0.13 m). Stepping (plan_step_turn30, plan_step_sideways) still falls at 15–30.
  omega: 20.0
  zeta: 1.0
  integral_omega: 1.0        # 1/s: integral action (a machine without a model must find its holding torques)
  # The legs carry the machine, not only their own inertia: at 20 rad/s, ζ 1 the stepping plans
  # tipped it (plan_step_turn30 and plan_step_sideways at seeds 1-3: the legs sagged in three-wheel
  # stance, a landed wheel took no load, the body rolled over its other side). Stiffer alone
  # (2-5x the stiffness at ζ 1) makes the over-constrained four-wheel stance bounce (posture_sine
  # wheel loads 6-94 kN, x-y RMS 14-18 cm); with the damping raised too it walks every flat plan.
  legs: {omega: 28.0, zeta: 2.8}
