# An 8° firm slope rising along +y (tan 8° = 0.1405), mapped: sideways stepping goes up it.
extent: {x: [-10, 10], y: [-10, 10]}
resolution: 0.1
base: {shape: slope, grade: 0.1405, heading_deg: 90}
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
map: {resolution: 0.2}
