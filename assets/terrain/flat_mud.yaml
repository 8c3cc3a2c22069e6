# Flat ground with two mud patches on the driving line, unmapped (the planner assumes firm soil).
# Mud: clayey soil in Wong's tables: n 0.5, k_c 13.19 kN/m^(n+1), k_phi 692.15 kN/m^(n+2),
# c 4.14 kPa, phi 13 deg; K 25 mm (softer shear response). Friction 0.4: wet clay.
extent: {x: [-15, 35], y: [-15, 15]}
resolution: 0.1
base: {shape: flat}
noise: {amplitude: 0.01, wavelength: 3.0, octaves: 3}
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
mud:
  - shape: ellipse
    center: [8, 0]
    semi_axes: [4, 3]
    soil: {friction: 0.4, k_c: 13190, k_phi: 692150, n: 0.5, cohesion: 4140, friction_angle_deg: 13, shear_modulus: 0.025}
  - shape: polygon
    vertices: [[16, -4], [22, -4], [23, 3], [15, 4]]
    soil: {friction: 0.4, k_c: 13190, k_phi: 692150, n: 0.5, cohesion: 4140, friction_angle_deg: 13, shear_modulus: 0.025}
map: {resolution: 0.2}
