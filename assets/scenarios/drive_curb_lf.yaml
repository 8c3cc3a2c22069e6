# 4 m straight ahead at 0.5 m/s with a 0.1 m curb under the left front wheel only (unmapped: the
# reference is for flat ground); the run lasts until the drive has stopped, then 3 s.
terrain: ../terrain/curb_lf.yaml
seed: 1
duration_s: auto
reference: {type: drive_straight, speed_mps: 0.5, distance_m: 4.0, acceleration_mps2: 0.25, start_delay_s: 1.0}
pass:
  base_roll_max_deg: 3.0
  base_xy_err_final_m: 0.1
  body_clearance_min_m: {min: 0.3}
