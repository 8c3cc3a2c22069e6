# plan_step_turn30 in the soft (terrain step_mud_bumps.yaml, the map flat): every wheel in an
# unmapped mud patch, and the LF wheel lands on an unmapped 0.1 m bump; tracked by the WBC.
# The run lasts beyond the plan: paced by the reference clock, the plan waits while the base
# lags in the clay (docs/plan-decisions.md).
terrain: ../terrain/step_mud_bumps.yaml
seed: 1
duration_s: 90
reference: {type: plan_step, turn_deg: 30, clearance_m: 0.15, start_delay_s: 1.0}
pass:
  base_xy_err_rms_m: 0.05
  base_yaw_err_rms_deg: 2.0
