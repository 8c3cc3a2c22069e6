# Stepping in the soft: the machine stands in an unmapped mud patch (the clayey soil of
# mud_bump.yaml) and two unmapped 0.1 m bumps lie where the LF wheel lands — one for the 30° step
# turn (plan_step_turn30_mud), one for the second sideways step (plan_step_sideways_mud). The
# planner's map is flat: it knows none of it.
extent: {x: [-15, 15], y: [-15, 15]}
resolution: 0.05
base: {shape: flat}
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
mud:
  - shape: ellipse
    center: [0, 0]
    semi_axes: [6, 5]
    soil: {friction: 0.4, k_c: 13190, k_phi: 692150, n: 0.5, cohesion: 4140, friction_angle_deg: 13, shear_modulus: 0.025}
features:
  - {kind: flat_top_bump, position: [1.34, 2.64], height: 0.1, size: 0.25, edge: 0.15}
  - {kind: flat_top_bump, position: [2.48, 2.62], height: 0.1, size: 0.25, edge: 0.15}
map: {resolution: 0.2}
