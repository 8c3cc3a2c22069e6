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
  # constant bias each run draws (turn-on bias repeatability). They sample internally at kHz and
  # output the mean over the last output period (their decimation filter).
  averaging_window_s: 0.01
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

# What the state estimator (docs/estimation.md) assumes beyond the sensors' own figures above.
estimator:
  gyro_bias_walk: 1.0e-5               # rad/s per √s: turn-on bias, slow thermal drift
  accelerometer_bias_walk: 1.0e-4      # m/s² per √s
  # A stance wheel's contact point does not slide sideways or sink: true up to side slip (≈ 1 % of
  # the speed on firm soil), tyre and soil compliance, and — for the normal — terrain the plan did
  # not know about. These errors are slow, not white: σ is set so that 100 Hz of them do not
  # outweigh the GNSS heading.
  wheel_lateral_velocity_noise: 0.2    # m/s
  wheel_normal_velocity_noise: 0.05    # m/s
  # The part of the wheels' side slip that lasts is a state, not noise: the ground slip, all
  # stance wheels sliding sideways together (a slide down a slope in clay), a Gauss–Markov process
  # of this spread and correlation time. As white noise only, the 10° clay side slope's slide
  # became 0.3–0.6 m of position error the filter was sure of: it rejected the fixes that said so.
  ground_slip_velocity_noise: 0.3      # m/s
  ground_slip_time_s: 2.0            # s
  gnss_gate_chi2: 16.27                # χ²(3) at 0.999: a fix further than this is an outlier
  wheel_gate_chi2: 10.83               # χ²(1) at 0.999, per row: a wheel climbing a bump is not "not moving along the normal"
  # No fix passing the gate this long (and the latest failing too): the filter, not two antennas,
  # is wrong; its position and velocity information is released. In the clay the wheel rows once
  # dragged the estimate 0.3 m below the body, the gate then rejected 1241 fixes, the height task
  # raised the body to match, and the machine rolled over; with the release it tracked at 5.8 cm
  # (docs/estimation.md).
  gnss_lockout_s: 1.0
  iterations: 2                        # Gauss–Newton iterations per step
  alignment_s: 1.0                     # start-up: the machine stands still this long (10 fixes)
