# [robustness] goal: 12 m along the contour of a 10° firm side slope at 0.5 m/s (the slope rises
# to the machine's left). Goal: downhill slide ≤ 0.1 m, attitude error ≤ 2°.
terrain: ../terrain/side_slope_10deg.yaml
seed: 1
duration_s: auto
reference: {type: drive_straight, speed_mps: 0.5, distance_m: 12.0, acceleration_mps2: 0.25, start_delay_s: 1.0}
pass:
  slide_m: 0.1
  base_attitude_err_max_deg: 2.0
