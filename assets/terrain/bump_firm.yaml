# Flat firm ground with one unmapped 0.15 m bump on the LF wheel's path (y = +1.62 m), 3 m
# ahead of it: the plan assumes flat ground; the controller must keep the base level over it.
extent: {x: [-15, 35], y: [-15, 15]}
resolution: 0.05
base: {shape: flat}
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
features:
  - {kind: flat_top_bump, position: [5.5, 1.62], height: 0.15, size: 0.8, edge: 0.4}
map: {resolution: 0.2}
