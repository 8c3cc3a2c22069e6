# Nightly steps sweep ([robustness]): the straight drive at a full-width step up, unmapped clay
# before and after it, of 0.05–0.25 m at 0.2–0.5 m/s, the clay's cohesion and friction angle over
# Wong's wet clays (2.07–4.14 kPa, 10–13°). The goal is the shipped one: climbed, or a controlled
# hold (accept_stall) with the heading error ≤ 5° and no slide beyond 0.2 m across the drive.
# Each sample its own terrain noise and sensor seed; the run lasts until the drive has stopped (or
# was held) and 3 s more.
scenario: ../scenarios/drive_step_0p2_clay.yaml
samples: 60
seed: 20261227
timeout_s: 300
set:
  duration_s: auto
vary:
  terrain.features[0].height: !Uniform {min: 0.05, max: 0.25}
  reference.speed_mps: !Uniform {min: 0.2, max: 0.5}
  terrain.mud[0].soil.cohesion: !Uniform {min: 2070, max: 4140}
  terrain.mud[0].soil.friction_angle_deg: !Uniform {min: 10, max: 13}
