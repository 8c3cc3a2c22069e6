# The whole-body planner (docs/plan-decisions.md): transcription, limits, cost weights, Ipopt.
transcription:
  # Cubic Hermite intervals per second, with constraints at each node and midpoint. With two
  # interior points per interval (1 interval/s) a stance wheel's axle rows over-determined each
  # interval's spline: the crab's exact-Hessian solve took 132 iterations, now 13 (docs/plan-decisions.md
  # "Nodes and midpoints, and the exact Hessian from the start"). 1.0/s lets the wheels slip
  # 1.4 mm/s between the points (the issue allows 1), 1.25/s took 55 iterations.
  intervals_per_s: 1.5
  points_per_interval: 2
  drive_speed_mps: 0.5        # a drive's duration: 1.5 × distance / this (room to speed up and slow down)
  min_duration_s: 4.0
  # Joint-limit rows at the nodes, where they repeat the variable bounds (degenerate when a joint
  # is on its limit). Without them the drive solves in fewer iterations (family median 209 → 173);
  # stepping keeps them: its plans reached without them tracked worse (docs/plan-decisions.md).
  joint_limit_rows_at_nodes: {drive: false, step: true}
  # A cold solve's straight-line guess replaced by the solution of the problem's QP at it, this
  # many times (docs/plan-decisions.md "A first guess from the local QP"; 0: not at all). Stepping: with the
  # multipliers below, 2 steps took the step turn in 1.38 s, 1 / 3 / 4 in 1.89 / 1.53 / 1.69 s (μ 1e-2);
  # 0 (no QP) 2.94 s. The drive gains nothing: its QPs cost what they save.
  first_guess_qp_steps: {drive: 0, step: 2}
  # ... and the solve starts from the last QP's multipliers: a primal-dual start at barrier
  # parameter mu, pushed `push` inside the bounds (docs/plan-decisions.md "The QP first guess's
  # multipliers"). BM_PlanStepTurn30 1.38 s and 18 iterations, against 2.13 s and 22 from the
  # QP's primal solution after three steps; the step family 6.4 s against 14.4 s. The drive
  # takes no QP step: with one and its multipliers 0.30 s against 0.26 s.
  first_guess_qp_multipliers: {mu: 1.0e-3, push: 1.0e-3}
limits:
  stability_margin_m: 0.3     # CoM projection inside the support polygon by at least this
  joint_limit_margin: 0.005   # rad (m on TELE): inside the joint limits, for the spline between its points; never leaving out the nominal posture (TELE rests on its lower limit: docs/plan-decisions.md)
  base_roll_pitch_deg: 5.0    # eq. 2
  base_angular_rate_dps: 10.0 # eq. 2, on the rpy rates
  shovel_speed_mps: 0.5       # eq. 3
  swing_clearance_inset_s: 0.5  # a stepping wheel is at its clearance from this far into its swing
  self_collision_min_distance_m: 0.2  # the arm's outer links from the body and front legs (plans are checked with FCL on the URDF's shapes)
  self_collision_constraint: true     # in the NLP, on sphere covers of those shapes (docs/plan-decisions.md)
  self_collision_sphere_cell_m: 0.3   # the covers' cells: a sphere per surface cell, at most half a cell diagonal out
  self_collision_softness_m: 0.005    # the smooth minimum over the sphere pairs: within log(n) × this of the true one
  min_base_height_m: 0.0      # the base's origin at least this above the map (0: no row). At 0.55 the plans moved: docs/plan-decisions.md
  body_clearance_m: 0.15      # the body's, cabin's and arm's collision shapes at least this above the map (BodyClearance; 0: no row)
weights:
  terminal_posture: 10.0      # eq. 4, per joint (rad², m²)
  wheel_speed_difference: 10.0 # LF/RF and LH/RH: Σ (v_i − v_j)² over the grid points ((m/s)²; eq. 5 squares the speeds first, see costs.hpp)
  smoothness_base: 1.0        # acceleration energy ∫ ẍ² dt of the base position
  smoothness_base_rotation: 10.0  # … of roll, pitch, yaw
  smoothness_joints: 0.1
  smoothness_wheels: 0.01
  arm_effort: 1.0             # Σ (arm joint rate)² dt
  base_attitude: 100.0        # Σ (roll² + pitch²) dt: a level base unless something asks otherwise
  wheel_rolling_step: 0.0     # stepping: Σ (wheel spin rate)² dt, rolling in clay pushes against its compaction (0: off; measured, docs/plan-decisions.md)
  base_height_drive: 10.0     # drives: Σ (z − h(x, y) − its start value)² dt, the body's height over the map held (0: off; without it a turn lifted the base to 1.44 m)
  base_height_step: 0.0       # stepping: Σ (z − z_start)² dt, the body held at its start height (0: off; docs/plan-decisions.md)
ipopt:
  tol: 1.0e-4
  constr_viol_tol: 1.0e-6
  max_iter: 2000              # stepping needed 800–1500 with the limited-memory Hessian alone
  # With a limited-memory Hessian the dual infeasibility keeps jittering long after the cost has
  # settled: stop once 10 iterations in a row are feasible to 1e-6, change the cost by < 1e-4
  # (relative) and have a dual infeasibility below acceptable_tol.
  acceptable_tol: 1.0
  acceptable_constr_viol_tol: 1.0e-6
  acceptable_obj_change_tol: 1.0e-4
  acceptable_iter: 10
  hessian: exact              # the Lagrangian's, from the first iteration; or limited-memory, or cost (the costs' alone): docs/plan-decisions.md
  mu_strategy: adaptive
  # Iterative refinement of every linear solve at least this many steps (Ipopt's 1); more where
  # the residual asks. 0: the crab's solves 39 → 29, the same 13 iterations, BM_PlanDriveCrab
  # ~101 → ~97 ms; the step turn the same.
  min_refinement_steps: 0
  # With hessian limited-memory, the Newton finish (newton_after, per maneuver below; docs/plan-decisions.md
  # "A Newton finish"): after that many limited-memory iterations the solve goes on from its
  # primal-dual point with the Lagrangian's exact Hessian. In the exact Hessian a constraint
  # sample whose multipliers are all below the floor adds no curvature (inactive rows:
  # self-collision, shovel speed, most of the support polygon's; at 0.1 the drive took 14
  # iterations in 0.39 s against 0.46 s, the step turn 1753); a primal-dual start begins at barrier parameter warm_start_mu, pushed warm_start_push inside the bounds.
  hessian_multiplier_floor: 1.0e-3
  warm_start_mu: 1.0e-6
  warm_start_push: 1.0e-8
  linear_solver: mumps         # or normal-equations, ours (docs/plan-decisions.md "A KKT solver of our own"); per maneuver below too
  # Per maneuver, over the above (docs/plan-decisions.md): linear_solver, limited_memory_aug_solver,
  # mu_oracle, alpha_for_y, newton_after, newton_regularization ({first, increase}: the exact
  # Hessian's inertia correction, δ_x tried first and the factor between trials; Ipopt's own is
  # 1e-4, then ×100, then ×8), hessian_without (constraint sets whose curvature the exact Hessian
  # leaves out, entries and all). Both maneuvers solve with the exact Hessian from the start and
  # MUMPS (our normal-equations solver needs a limited-memory Hessian's diagonal block), with
  # Ipopt's inertia correction: the step turn took 28 iterations with it, 39 with {1e-2, 3}. The
  # drive's support polygon is inactive (the CoM ~1.2 m inside), and its curvature made every
  # interval's Hessian block dense (the CoM sees every joint): without it BM_PlanDriveCrab 0.35 s
  # instead of 0.54, the nine drives' median 0.35 s (0.49). Stepping's is active: there it cost
  # iterations (family median 43 against 27). The drive's self-collision row (the arm ≥ 1.4 m
  # from the body) is left out too since its Hessian is in closed form and its start carried
  # over: the nine drives 1.11 s against 1.21 with it above a multiplier floor of 1, the same
  # iterations (worst 14; before those changes, without it, 111: docs/plan-decisions.md).
  # hessian_multiplier_floors: a set's own floor over hessian_multiplier_floor (above). Stepping's
  # family with the self-collision floor at 1 took 49 s against 14.6 s.
  # mumps_ordering (shared or per maneuver): MUMPS's fill-reducing ordering, amd, amf, scotch,
  # pord, metis, qamd or auto (MUMPS's choice). The drive's KKT matrix factors faster on AMD's:
  # BM_PlanDriveCrab 156 ms against 181 with auto; the step turn's slower (1.58 s against 1.15).
  # newton_regularization.carry_until (docs/plan-decisions.md "The inertia correction, carried over"): the
  # crab's first Newton steps each need a third of the last one's δ_x, which Ipopt finds by a
  # factorization without δ and one with it; carried over, one. With first 1.0 (its first
  # regularized step needs ~1): BM_PlanDriveCrab 136 ms, 13 iterations, against 155 ms and 14;
  # the drive family 1.26 s against 1.43 s. Stepping's gains nothing (the step turn 1.25 s).
  drive:
    hessian_without: [support_polygon, self_collision]
    mumps_ordering: amd
    newton_regularization: {first: 1.0, carry_until: 1.0e-3}
    # jacobian_regularization (shared or per maneuver): always, or when-singular (Ipopt's). The
    # crab's first KKT matrix is near singular: without δ_c there MUMPS factors it three times.
    # BM_PlanDriveCrab 128 ms against 133; the step turn's 1.29 s against 1.06, so not there.
    jacobian_regularization: always
  step: {}
