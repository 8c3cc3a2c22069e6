# The 10° firm side slope with an unmapped clay patch on the driving line (Wong's clay: tan φ =
# tan 13° ≈ 0.23, below the controller's assumed μ 0.5).
extent: {x: [-10, 25], y: [-12, 12]}
resolution: 0.1
base: {shape: slope, grade: 0.1763, heading_deg: 90}
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
mud:
  - {shape: ellipse, center: [7, 0], semi_axes: [4, 3.5], soil: {friction: 0.4, k_c: 13190, k_phi: 692150, n: 0.5, cohesion: 4140, friction_angle_deg: 13, shear_modulus: 0.025}}
map: {resolution: 0.2}
