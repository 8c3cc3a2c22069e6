# [robustness] goal: the 10° side slope with an unmapped clay patch on the way. Goal: downhill
# slide ≤ 0.3 m.
terrain: ../terrain/side_slope_10deg_clay.yaml
seed: 1
duration_s: auto
reference: {type: drive_straight, speed_mps: 0.5, distance_m: 12.0, acceleration_mps2: 0.25, start_delay_s: 1.0}
# A stall (controller.yaml's reference_pace.hold_*) ends in a hold where the machine stands.
accept_stall: true
pass:
  slide_m: 0.3
  base_yaw_err_max_deg: 5.0
