# The planner's sideways stepping (issue [planner]): 0.5 m to the left, twice — two rounds of the
# four steps LH, LF, RH, RF, 1 m in all, the heading kept; planned on the map, tracked by the WBC.
terrain: ../terrain/flat_firm.yaml
seed: 1
# The plan is 36 s; the controller's clock waits for the base (docs/wbc.md): 45–57 s at seeds 1–3
# on the plans since the rows at the fixed start went (docs/plan-decisions.md), seed 2's past a 90 s run.
duration_s: 120
reference: {type: plan_step, left_m: 1.0, cycles: 2, clearance_m: 0.15, start_delay_s: 1.0}
pass:
  base_xy_err_rms_m: 0.05
  base_yaw_err_rms_deg: 2.0
