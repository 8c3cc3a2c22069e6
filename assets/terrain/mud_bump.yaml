# The bump of bump_firm.yaml inside an unmapped mud patch (clayey soil, Wong's tables; see
# flat_mud.yaml): the wheels sink, slip and meet the bump in the soft.
extent: {x: [-15, 35], y: [-15, 15]}
resolution: 0.05
base: {shape: flat}
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
mud:
  - shape: ellipse
    center: [5.5, 0]
    semi_axes: [5, 4]
    soil: {friction: 0.4, k_c: 13190, k_phi: 692150, n: 0.5, cohesion: 4140, friction_angle_deg: 13, shear_modulus: 0.025}
features:
  - {kind: flat_top_bump, position: [5.5, 1.62], height: 0.15, size: 0.8, edge: 0.4}
map: {resolution: 0.2}
