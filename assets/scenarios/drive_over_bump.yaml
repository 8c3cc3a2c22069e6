# 8 m at 0.5 m/s on firm ground with a flat-ground reference; an unmapped 0.15 m bump lies under
# the LF wheel's path (terrain bump_firm.yaml). The base must stay level.
terrain: ../terrain/bump_firm.yaml
seed: 1
duration_s: 22
reference: {type: drive_straight, speed_mps: 0.5, distance_m: 8.0, acceleration_mps2: 0.25, start_delay_s: 1.0}
pass:
  base_roll_max_deg: 2.0
  base_pitch_max_deg: 2.0
  base_height_err_rms_m: 0.03
