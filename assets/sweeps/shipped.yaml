# Every shipped scenario with both controllers at seeds 1–3: the table of current figures that
# docs/wbc.md quotes (scripts/doc-figures renders it from this sweep's sweep.json). Each run uses
# its scenario's own duration, terrain and plan; only the controller and the seed change.
scenario: stand_flat    # the base; the grid names each run's scenario
samples: 1
seed: 1
seeds: scenario
timeout_s: 600
grid:
  scenario: [drive_arc_flat, drive_curb_lf, drive_mud_bump, drive_over_bump, drive_side_slope_10deg,
             drive_side_slope_10deg_clay, drive_step_0p2, drive_step_0p2_clay, drive_straight_flat,
             estimator_arc_60s, estimator_gnss_faults, plan_drive_crab, plan_drive_crab_mud,
             plan_step_sideways, plan_step_sideways_mud, plan_step_sideways_slope8, plan_step_turn30,
             plan_step_turn30_mud, posture_sine, stand_flat, stand_slope_15deg]
  controller: [wbc, joint-pd]
  seed: [1, 2, 3]
