# Flat, firm ground: the calibration terrain (standing and straight driving).
# Soil: dry sand in Wong's tables (Theory of Ground Vehicles): n 1.1, k_c 0.99 kN/m^(n+1),
# k_phi 1528.43 kN/m^(n+2), c 1.04 kPa, phi 28 deg; K 10 mm.
extent: {x: [-15, 35], y: [-15, 15]}   # m
resolution: 0.1                        # m
base: {shape: flat}
soil: {friction: 0.8, k_c: 990, k_phi: 1528430, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
map: {resolution: 0.2}
