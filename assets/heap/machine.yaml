# HEAP-class walking excavator: actuation, limits, hydraulics and nominal posture.
#
# This file is the single source of the joint limits: scripts/gen_heap_urdf.py copies them into
# heap.urdf, and walkex::model refuses to load a URDF whose limits disagree with this file.
# Continuous joints (wheels, TURN, EE_YAW) have no position limits: give only velocity and effort.
# Units are SI: rad, m, rad/s, m/s, N·m (revolute) or N (prismatic), s.
#
# Sources: kinematics and ranges from the public HEAP description (rsl_heap mm_parameters); the
# actuation modes from the paper (Section IV); cylinder speeds from the machine notes. Torque
# limits and hydraulic dynamics are not public: each is chosen and the reasoning is given below.
#
# Torque-limit reasoning (all legs). Weight 14.6 t × 9.81 = 143 kN. On three legs with the arm
# extended over one side, one leg can carry up to ≈ 60 % of it: 86 kN. HFE lever arm (horizontal,
# HFE axis to contact point) ≈ 1.2·cos(0.3) + 0.5 = 1.65 m → 142 kN·m; with 1.75× margin for
# dynamic loads: 250 kN·m. HAA (about z) resists lateral traction μ·N = 0.7·86 kN at ≈ 1.7 m
# → 100 kN·m → 150 kN·m. STEER: tyre scrub torque ≈ μ·N·0.3 m (patch radius) = 18 kN·m → 40 kN·m.
#
# Joint-speed reasoning: cylinder speed / lever arm of the cylinder about the joint.

# Hydraulic parameter sets, shared by joints of the same kind (YAML anchors).
hydraulics_presets:
  # Leg cylinders through pressure-feedback valves. Dead time of valve + hoses ≈ 30 ms and a
  # pressure-loop bandwidth of ≈ 3 Hz (τ = 1/(2π·3) ≈ 0.05 s): the paper's "few Hz, tens of ms".
  leg_torque: &leg_torque
    dead_time_s: 0.03
    pressure_time_constant_s: 0.05
    coulomb_friction: 3000.0      # N·m; seal friction ≈ 1–2 % of full load
    viscous_friction: 8000.0      # N·m·s/rad
    static_friction: 4000.0       # N·m; breakaway above Coulomb
    stribeck_velocity: 0.01       # rad/s; below it friction rises from Coulomb to breakaway
    # Elastic seal travel before breakaway (LuGre bristles): ≈ 0.1–0.4 mm of cylinder stroke on
    # a 0.3–0.4 m lever; 1 mrad keeps the presliding spring soft enough for 1 kHz physics.
    presliding_displacement: 0.001  # rad
    flow_limited_speed: 0.5       # rad/s; the pump's flow share at full stroke speed
  arm_torque: &arm_torque
    dead_time_s: 0.03
    pressure_time_constant_s: 0.05
    coulomb_friction: 4000.0
    viscous_friction: 10000.0
    static_friction: 5000.0
    stribeck_velocity: 0.01
    presliding_displacement: 0.001  # rad
    flow_limited_speed: 0.35      # overwritten per joint below where the cylinder differs
  # Velocity-controlled drives (rotary motors through proportional valves). The controller only
  # knows a linear current map; the true map has a dead band, a power-law shape and a lag.
  velocity_motor: &velocity_motor
    dead_time_s: 0.03
    lag_time_constant_s: 0.12     # spool + motor response
    dead_band: 0.08               # fraction of full command with no flow
    flow_exponent: 1.4            # true flow ∝ (normalised current)^1.4 past the dead band
    gain_error: 0.1               # true full-scale flow is 10 % above what the controller assumes
    load_droop: 0.1               # speed lost at full rated effort (leakage grows with pressure)

joints:
  # ---- front legs --------------------------------------------------------------------------
  LF_HAA:
    mode: torque
    encoder: true
    limits: {lower: -0.5201, upper: 0.7802, velocity: 0.5, effort: 150000.0}
    hydraulics: *leg_torque
  LF_HFE:
    mode: torque
    encoder: true
    limits: {lower: -0.3159, upper: 0.8238, velocity: 0.5, effort: 250000.0}
    hydraulics: *leg_torque
  LF_STEER:
    mode: torque
    encoder: true
    # 0.5 rad/s: leg cylinders 0.2 m/s on a ≈ 0.4 m lever.
    limits: {lower: -0.8517, upper: 0.8115, velocity: 0.5, effort: 40000.0}
    hydraulics: *leg_torque
  LF_WHEEL:
    mode: velocity
    encoder: false                # no wheel encoders: speed is inferred from wheel position
    # 4.45 rad/s motor limit (≈ 2.8 m/s at the 0.6296 m rim). Effort: traction μ·N·r with
    # N = 50 kN → 22 kN·m; 30 kN·m.
    limits: {velocity: 4.45, effort: 30000.0}
    hydraulics: *velocity_motor
  RF_HAA:
    mode: torque
    encoder: true
    limits: {lower: -0.7802, upper: 0.5201, velocity: 0.5, effort: 150000.0}
    hydraulics: *leg_torque
  RF_HFE:
    mode: torque
    encoder: true
    limits: {lower: -0.3159, upper: 0.8238, velocity: 0.5, effort: 250000.0}
    hydraulics: *leg_torque
  RF_STEER:
    mode: torque
    encoder: true
    limits: {lower: -0.8115, upper: 0.8517, velocity: 0.5, effort: 40000.0}
    hydraulics: *leg_torque
  RF_WHEEL:
    mode: velocity
    encoder: false
    limits: {velocity: 4.45, effort: 30000.0}
    hydraulics: *velocity_motor
  # ---- hind legs (HFE before HAA) ----------------------------------------------------------
  LH_HFE:
    mode: torque
    encoder: true
    # The hind leg is longer (1.68 m to the hub) and carries the cabin's counterweight side.
    limits: {lower: -0.8343, upper: 0.2618, velocity: 0.5, effort: 250000.0}
    hydraulics: *leg_torque
  LH_HAA:
    mode: torque
    encoder: true
    limits: {lower: -0.7313, upper: 0.5428, velocity: 0.5, effort: 150000.0}
    hydraulics: *leg_torque
  LH_STEER:
    mode: torque
    encoder: true
    limits: {lower: -0.8167, upper: 1.2863, velocity: 0.5, effort: 40000.0}
    hydraulics: *leg_torque
  LH_WHEEL:
    mode: velocity
    encoder: false
    limits: {velocity: 4.45, effort: 30000.0}
    hydraulics: *velocity_motor
  RH_HFE:
    mode: torque
    encoder: true
    limits: {lower: -0.8343, upper: 0.2618, velocity: 0.5, effort: 250000.0}
    hydraulics: *leg_torque
  RH_HAA:
    mode: torque
    encoder: true
    limits: {lower: -0.5428, upper: 0.7313, velocity: 0.5, effort: 150000.0}
    hydraulics: *leg_torque
  RH_STEER:
    mode: torque
    encoder: true
    limits: {lower: -1.2863, upper: 0.8167, velocity: 0.5, effort: 40000.0}
    hydraulics: *leg_torque
  RH_WHEEL:
    mode: velocity
    encoder: false
    limits: {velocity: 4.45, effort: 30000.0}
    hydraulics: *velocity_motor
  # ---- arm ---------------------------------------------------------------------------------
  TURN:
    mode: velocity
    encoder: true
    # 1.047 rad/s slew limit (machine data). Effort: slewing motor through the ring gear;
    # accelerating the arm's ≈ 2·10⁴ kg·m² about z at 1 rad/s² plus margin → 60 kN·m.
    limits: {velocity: 1.047, effort: 60000.0}
    hydraulics: *velocity_motor
  BOOM:
    mode: torque
    encoder: true
    # Cylinder 0.132 m/s on a ≈ 0.38 m lever → 0.35 rad/s. Effort: the arm (4.1 t) with its CoM
    # up to ≈ 4 m out → 163 kN·m, plus digging reserve → 400 kN·m.
    limits: {lower: -1.34, upper: 0.44, velocity: 0.35, effort: 400000.0}
    hydraulics:
      <<: *arm_torque
      flow_limited_speed: 0.35
  DIPPER:
    mode: torque
    encoder: true
    # Cylinder 0.371 m/s on a ≈ 0.5 m lever → 0.74 rad/s. Effort: 2.7 t at ≈ 2.5 m → 67 kN·m,
    # with digging reserve → 200 kN·m.
    limits: {lower: 0.58, upper: 2.78, velocity: 0.74, effort: 200000.0}
    hydraulics:
      <<: *arm_torque
      flow_limited_speed: 0.74
  TELE:
    mode: torque
    encoder: true
    # Direct-acting cylinder: 0.755 m/s. Effort in N: 1.5 t along the axis plus its very high,
    # nonlinear static friction (paper, Section IV) → 60 kN.
    limits: {lower: 0.0, upper: 1.8, velocity: 0.755, effort: 60000.0}
    hydraulics:
      dead_time_s: 0.03
      pressure_time_constant_s: 0.05
      coulomb_friction: 6000.0    # N; telescopic slides with wear pads
      viscous_friction: 20000.0   # N·s/m
      static_friction: 15000.0    # N; stick-slip: breakaway 2.5× the sliding friction
      stribeck_velocity: 0.005    # m/s; a narrow Stribeck dip makes the stick-slip
      presliding_displacement: 0.0005  # m
      flow_limited_speed: 0.755   # m/s
  EE_PITCH:
    mode: torque
    encoder: true
    # Cylinder 0.398 m/s on a ≈ 0.3 m lever → 1.3 rad/s. Effort: 1 t at 0.6 m → 6 kN·m, plus
    # breakout force reserve → 30 kN·m.
    limits: {lower: -0.35, upper: 2.28, velocity: 1.3, effort: 30000.0}
    hydraulics:
      <<: *arm_torque
      coulomb_friction: 800.0
      viscous_friction: 2000.0
      static_friction: 1000.0
      flow_limited_speed: 1.3
  EE_ROLL:
    mode: velocity
    encoder: true
    # Rototilt tilt cylinders: not public; 0.5 rad/s is typical of tiltrotators of this class.
    limits: {lower: -0.698, upper: 0.698, velocity: 0.5, effort: 10000.0}
    hydraulics: *velocity_motor
  EE_YAW:
    mode: velocity
    encoder: true
    # Rototilt rotation motor: 0.898 rad/s (machine data).
    limits: {velocity: 0.898, effort: 10000.0}
    hydraulics: *velocity_motor

# Nominal posture (joint name → position). Front HFE 0.3 and hind HFE −0.29 put all four wheel
# centres ≈ 0.31 m below BASE; the arm tucked in front. Joints not listed are 0.
nominal_posture:
  LF_HFE: 0.3
  RF_HFE: 0.3
  LH_HFE: -0.29
  RH_HFE: -0.29
  TURN: 0.0
  BOOM: -1.2
  DIPPER: 2.0
  TELE: 0.0
  EE_PITCH: 2.2
  EE_ROLL: 0.0
  EE_YAW: 0.0
