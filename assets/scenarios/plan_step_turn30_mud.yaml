# plan_step_turn30 in the soft (terrain step_mud_bumps.yaml, the map flat): every wheel in an
# unmapped mud patch, and the LF wheel lands on an unmapped 0.1 m bump; tracked by the WBC.
# The run lasts beyond the plan: paced by the reference clock, the plan waits while the base
# lags in the clay (docs/plan-decisions.md): at seed 3 its 20 s plan ends 92.7 s into the run
# (at 90 s its clock had reached 19.15 s), so the run lasts 120 s.
terrain: ../terrain/step_mud_bumps.yaml
seed: 1
duration_s: 120
reference: {type: plan_step, turn_deg: 30, clearance_m: 0.15, start_delay_s: 1.0}
pass:
  base_xy_err_rms_m: 0.05
  base_yaw_err_rms_deg: 2.0
