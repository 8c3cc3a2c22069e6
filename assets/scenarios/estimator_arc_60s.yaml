# The state estimator's consistency run: 60 s on firm ground — start-up alignment while standing,
# then 26 m at 0.5 m/s on a gentle left arc (50 m radius) whose LF wheel crosses the unmapped
# 0.15 m bump. Run with --estimator tsif: the estimate's errors against the twin's truth and its
# NEES are the checks (issue [estimation]).
terrain: ../terrain/bump_firm.yaml
seed: 1
duration_s: 60
reference: {type: drive_arc, speed_mps: 0.5, distance_m: 26.0, acceleration_mps2: 0.25, start_delay_s: 2.0, curvature_per_m: 0.02}
pass:
  est_pos_err_rms_m: 0.02
  est_roll_pitch_err_rms_deg: 0.2
  est_yaw_err_rms_deg: 0.5
  est_vel_err_rms_mps: 0.03
  est_nees_out_of_bounds_ratio: 0.1
