# HEAP's sensors: what the twin simulates and what the state estimator assumes (one file, so the
# two agree). Noise figures are 1-σ; SI units.
#
# Sources: MACHINE.md (RTK-GNSS, IMUs on the chassis and the cabin, encoders on every joint but
# the wheels, cylinder pressures on the torque joints). Figures are those of the sensor classes
# fitted to machines like this one; each is justified next to it.

joints:
  latency_s: 0.01                # CAN feedback at 100 Hz: one frame period
  encoder_noise: 2.0e-5          # rad (m on TELE): 16-bit absolute encoders, ≈ 1e-4 rad steps, dithered
  encoder_velocity_noise: 2.0e-3 # rad/s: finite differences of that at 100 Hz, filtered
  effort_noise: 0.005            # of the effort limit: pressure sensors ≈ 0.5 % of full scale

imus:
  # Industrial MEMS IMUs (the class of an Xsens MTi-600): white noise per 100 Hz sample, and a
  # constant bias each run draws (turn-on bias repeatability).
  chassis:
    gyro_noise: 2.0e-3           # rad/s
    accelerometer_noise: 0.03    # m/s²
    gyro_bias: 5.0e-4            # rad/s (≈ 0.03 °/s)
    accelerometer_bias: 0.02     # m/s²
  cabin:
    gyro_noise: 2.0e-3
    accelerometer_noise: 0.03
    gyro_bias: 5.0e-4
    accelerometer_bias: 0.02

gnss:
  rate_hz: 10                    # RTK fixes
  noise_m: 0.02                  # per axis, RTK fix
  # Two antennas on the cabin roof's rear corners (the cabin box spans x −2.1…0.9, y ±1.1,
  # z 0…1.3 in the CABIN frame): a 1.8 m baseline gives heading.
  antennas:
    - {frame: CABIN, position: [-1.8, 0.9, 1.4]}
    - {frame: CABIN, position: [-1.8, -0.9, 1.4]}
