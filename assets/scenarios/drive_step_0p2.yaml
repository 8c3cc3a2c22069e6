# [robustness] goal: a full-width 0.2 m firm step edge at 0.3 m/s, unmapped (the reference is for
# flat ground). Goal: climbed with pitch ≤ 2.5°.
terrain: ../terrain/step_edge_0p2.yaml
seed: 1
duration_s: auto
reference: {type: drive_straight, speed_mps: 0.3, distance_m: 9.0, acceleration_mps2: 0.25, start_delay_s: 1.0}
pass:
  base_pitch_max_deg: 2.5
  base_xy_err_final_m: 0.1
