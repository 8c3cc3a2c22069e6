# The state estimator's GNSS faults while driving 12 m at 0.5 m/s on firm ground: a 5 s outage
# at cruising speed, 10 s into the drive (the IMUs and the stance wheels carry the estimate), then one fix 2 m off
# (it must be gated out). Run with --estimator tsif (issue [estimation]).
terrain: ../terrain/flat_firm.yaml
seed: 1
duration_s: 30
reference: {type: drive_straight, speed_mps: 0.5, distance_m: 12.0, acceleration_mps2: 0.25, start_delay_s: 1.5}
sensor_faults:
  gnss_outage: {start_s: 14.0, duration_s: 5.0}
  gnss_outlier: {at_s: 23.0, offset_m: 2.0}
pass:
  est_outage_drift_m: 0.10
  est_recovery_jump_chi2: 16.27      # χ²(3) at 0.999 against the covariance before the first fix
  est_outlier_pos_err_m: 0.05
  est_pos_err_rms_m: 0.02
  est_yaw_err_rms_deg: 0.5
  est_roll_pitch_err_rms_deg: 0.2
  est_vel_err_rms_mps: 0.03
