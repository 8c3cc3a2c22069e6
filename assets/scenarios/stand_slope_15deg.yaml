# [robustness] goal: standing 60 s on a 15° firm slope, facing up it. Goal: drift ≤ 1 cm.
terrain: ../terrain/slope_15deg.yaml
seed: 1
duration_s: 60
reference: {type: stand}
pass:
  base_drift_m: 0.01
