# drive_over_bump in an unmapped mud patch.
terrain: ../terrain/mud_bump.yaml
seed: 1
duration_s: 22
reference: {type: drive_straight, speed_mps: 0.5, distance_m: 8.0, acceleration_mps2: 0.25, start_delay_s: 1.0}
pass:
  base_roll_max_deg: 2.0
  base_pitch_max_deg: 2.0
  base_height_err_rms_m: 0.03
