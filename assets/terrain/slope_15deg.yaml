# A 15° firm slope rising along +x (tan 15° = 0.268).
extent: {x: [-12, 12], y: [-10, 10]}
resolution: 0.1
base: {shape: slope, grade: 0.268, heading_deg: 0}
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
map: {resolution: 0.2}
