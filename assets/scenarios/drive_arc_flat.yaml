# A left turn on a 12 m radius at 0.5 m/s (6 m of arc, ≈ 29°) on flat firm ground: every wheel
# steered about the turning centre, each spinning at its own ground speed. Not one of the
# issue's checks; it exercises the rolling constraint's turning term in closed loop.
terrain: ../terrain/flat_firm.yaml
seed: 1
duration_s: 18
reference: {type: drive_arc, speed_mps: 0.5, distance_m: 6.0, acceleration_mps2: 0.25, start_delay_s: 2.0, curvature_per_m: 0.0833}
pass:
  base_xy_err_final_m: 0.1
  base_yaw_err_rms_deg: 1.0
  lateral_slip_ratio_max: 0.05
