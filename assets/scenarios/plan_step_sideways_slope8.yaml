# [robustness] goal: 1 m sideways up an 8° firm slope by stepping (the map has the slope). Goal:
# body clearance ≥ 0.1 m while planned and tracked.
terrain: ../terrain/slope_8deg_left.yaml
seed: 1
duration_s: 150
reference: {type: plan_step, left_m: 1.0, cycles: 2, clearance_m: 0.15, start_delay_s: 1.0}
pass:
  body_clearance_min_m: {min: 0.1}
  base_xy_err_rms_m: 0.05
