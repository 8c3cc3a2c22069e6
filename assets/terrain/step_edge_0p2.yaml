# Flat firm ground with a full-width 0.2 m step up at x = 5 (a 0.1 m sine ramp), unmapped.
extent: {x: [-8, 20], y: [-10, 10]}
resolution: 0.05
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
features:
  - {kind: step_edge, position: [5.0, 0.0], height: 0.2, size: 0.1, direction_deg: 0}
map: {resolution: 0.2}
