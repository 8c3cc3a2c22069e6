# Flat, firm ground: the calibration terrain (standing and straight driving).
# Firm ground is the stiff limit of Bekker's law: dry sand's n, k_c, c, phi and K (Wong, Theory of
# Ground Vehicles: n 1.1, k_c 0.99 kN/m^(n+1), c 1.04 kPa, phi 28 deg) with k_phi raised from
# 1.53 to 50 MN/m^(n+2), so that a 3.6 t wheel sinks about 2 cm (dry sand: 16 cm).
extent: {x: [-15, 35], y: [-15, 15]}   # m
resolution: 0.1                        # m
base: {shape: flat}
soil: {friction: 0.8, k_c: 990, k_phi: 5.0e7, n: 1.1, cohesion: 1040, friction_angle_deg: 28, shear_modulus: 0.01}
map: {resolution: 0.2}
