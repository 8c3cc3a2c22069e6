# Nightly sweep of the planner and the tracking of its plans: the crab drive, the turn on the
# spot by steps and the sideways steps, each on firm ground and in unmapped mud (a grid over the
# six scenarios), with each goal's sideways part drawn from 0.5–1.0 m and its turn from ±30°
# (over the scenario's own forward distance). 34 samples per maneuver, 204 in all; each sample
# plans on its terrain's map, then runs on the twin.
scenario: plan_drive_crab
samples: 34
seed: 20261225
timeout_s: 900
grid:
  scenario: [plan_drive_crab, plan_drive_crab_mud, plan_step_turn30, plan_step_turn30_mud,
             plan_step_sideways, plan_step_sideways_mud]
vary:
  reference.left_m: !Uniform {min: 0.5, max: 1.0}
  reference.turn_deg: !Uniform {min: -30, max: 30}
