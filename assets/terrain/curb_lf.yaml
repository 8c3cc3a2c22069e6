# Flat firm ground with a curb in the left front wheel's track only: 1 m long, 0.8 m wide,
# 0.1 m high, its sides running out over 0.15 m (drive_curb_lf.yaml drives over it).
extent: {x: [-6, 12], y: [-6, 6]}
resolution: 0.05
features:
  - {kind: box, position: [5.0, 1.62], length: 1.0, width: 0.8, height: 0.1, ramp: 0.15}
