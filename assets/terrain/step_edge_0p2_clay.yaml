# The 0.2 m step up at x = 5 in clay: the ground before and after it is Wong's clay, unmapped.
extent: {x: [-8, 20], y: [-10, 10]}
resolution: 0.05
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
mud:
  - {shape: polygon, vertices: [[0, -6], [12, -6], [12, 6], [0, 6]], soil: {friction: 0.4, k_c: 13190, k_phi: 692150, n: 0.5, cohesion: 4140, friction_angle_deg: 13, shear_modulus: 0.025}}
features:
  - {kind: step_edge, position: [5.0, 0.0], height: 0.2, size: 0.1, direction_deg: 0}
map: {resolution: 0.2}
