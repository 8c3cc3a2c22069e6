# 5 m straight ahead at 0.5 m/s on flat firm ground.
terrain: ../terrain/flat_firm.yaml
seed: 1
duration_s: 16
reference: {type: drive_straight, speed_mps: 0.5, distance_m: 5.0, acceleration_mps2: 0.25, start_delay_s: 1.0}
pass:
  base_xy_err_final_m: 0.05
  lateral_slip_ratio_max: 0.02
