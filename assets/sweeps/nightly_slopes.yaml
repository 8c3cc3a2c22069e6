# Nightly slopes-and-steps sweep ([robustness]): the 12 m drive along the contour of a side slope
# of 3–11° (grade 0.05–0.2), at 0.3–0.7 m/s, starting on the slope at a heading of ±5° off the
# contour; the goal is the shipped one (downhill slide ≤ 0.1 m). Each sample its own terrain noise
# and sensor seed. The run lasts until the drive has stopped and 3 s more.
scenario: ../scenarios/drive_side_slope_10deg.yaml
samples: 60
seed: 20261226
timeout_s: 300
set:
  duration_s: auto
vary:
  terrain.base.grade: !Uniform {min: 0.05, max: 0.2}
  reference.speed_mps: !Uniform {min: 0.3, max: 0.7}
  start.yaw_deg: !Uniform {min: -5.0, max: 5.0}
