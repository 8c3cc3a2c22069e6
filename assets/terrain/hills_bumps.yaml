# Rolling hills with rough noise, a mapped step and unmapped bumps and rocks: the terrain the
# controller must adapt to without the plan knowing. The map is coarser and has height errors.
extent: {x: [-15, 35], y: [-15, 15]}
resolution: 0.1
base: {shape: hills, amplitude: 0.4, wavelength: 24}
noise: {amplitude: 0.03, wavelength: 2.0, octaves: 4}
soil: {friction: 0.7, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
features:
  - {kind: step_edge, position: [20, 0], height: 0.15, size: 0.3, direction_deg: 0, mapped: true}
  - {kind: gaussian_bump, position: [6, 1.6], height: 0.2, size: 0.35}
  - {kind: flat_top_bump, position: [10, -1.3], height: 0.12, size: 0.5, edge: 0.2}
  - {kind: rock, position: [14, 1.2], height: 0.18, size: 0.4}
random_features:
  - {kind: gaussian_bump, count: 12, x: [0, 30], y: [-6, 6], height: [0.03, 0.12], size: [0.2, 0.6]}
  - {kind: rock, count: 6, x: [0, 30], y: [-6, 6], height: [0.05, 0.15], size: [0.15, 0.35]}
map: {resolution: 0.4, elevation_noise: 0.02}
