# Nightly terrain-robustness sweep of the drive: 8 m straight through an unmapped mud patch over
# two unmapped bumps, at 0.2–0.8 m/s, with whole-body control. Each sample draws its bumps
# (0–0.25 m high, anywhere along the first 8 m, under the left or the right wheels), its mud patch
# (where it lies, how big, and its soil over the ranges of Wong's wet clays: n 0.5–0.7,
# k_c 13.19–16.03 kN/m^(n+1), k_phi 692–1263 kN/m^(n+2), c 2.07–4.14 kPa, φ 10–13°), its speed,
# and its own terrain noise and sensor seed. The run lasts 45 s: the slowest drive (8 m at
# 0.2 m/s after a 1 s start and its ramps) ends within it.
scenario: ../scenarios/drive_mud_bump.yaml
samples: 200
seed: 20261224
timeout_s: 300
set:
  duration_s: 45
  terrain.features:
    - {kind: flat_top_bump, position: [3.0, 1.62], height: 0.1, size: 0.8, edge: 0.4}
    - {kind: flat_top_bump, position: [6.0, -1.62], height: 0.1, size: 0.8, edge: 0.4}
vary:
  reference.speed_mps: !Uniform {min: 0.2, max: 0.8}
  terrain.features[0].height: !Uniform {min: 0.0, max: 0.25}
  terrain.features[0].position[0]: !Uniform {min: 1.0, max: 8.0}
  terrain.features[0].position[1]: !UniformDiscrete {values: [1.62, -1.62]}
  terrain.features[1].height: !Uniform {min: 0.0, max: 0.25}
  terrain.features[1].position[0]: !Uniform {min: 1.0, max: 8.0}
  terrain.features[1].position[1]: !UniformDiscrete {values: [1.62, -1.62]}
  terrain.mud[0].center[0]: !Uniform {min: 2.0, max: 9.0}
  terrain.mud[0].semi_axes[0]: !Uniform {min: 1.0, max: 5.0}
  terrain.mud[0].soil.n: !Uniform {min: 0.5, max: 0.7}
  terrain.mud[0].soil.k_c: !Uniform {min: 13190, max: 16030}
  terrain.mud[0].soil.k_phi: !Uniform {min: 692150, max: 1262530}
  terrain.mud[0].soil.cohesion: !Uniform {min: 2070, max: 4140}
  terrain.mud[0].soil.friction_angle_deg: !Uniform {min: 10, max: 13}
