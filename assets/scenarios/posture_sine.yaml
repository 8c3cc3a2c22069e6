# Base posture sines at 0.1 Hz while standing: height ±0.1 m, roll and pitch ±3°; the legs move
# the base, the wheels stay put. Tracked with RMS error below 10 % of each amplitude.
terrain: ../terrain/flat_firm.yaml
seed: 1
duration_s: 20
reference: {type: posture_sine, height_amplitude_m: 0.1, roll_amplitude_deg: 3, pitch_amplitude_deg: 3, frequency_hz: 0.1}
pass:
  base_height_err_rms_m: 0.01
  base_roll_err_rms_deg: 0.3
  base_pitch_err_rms_deg: 0.3
