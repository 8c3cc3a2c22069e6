# Standing on flat firm ground for a minute: the controller must hold the base still and level.
terrain: ../terrain/flat_firm.yaml
seed: 1
duration_s: 60
reference: {type: stand}
pass:
  base_drift_m: 0.01
  base_roll_max_deg: 0.2
  base_pitch_max_deg: 0.2
