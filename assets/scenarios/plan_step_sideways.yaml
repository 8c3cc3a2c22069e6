# The planner's sideways stepping (issue [planner]): 0.5 m to the left, twice — two rounds of the
# four steps LH, LF, RH, RF, 1 m in all, the heading kept; planned on the map, tracked by the WBC.
terrain: ../terrain/flat_firm.yaml
seed: 1
duration_s: 90
reference: {type: plan_step, left_m: 1.0, cycles: 2, clearance_m: 0.15, start_delay_s: 1.0}
pass:
  base_xy_err_rms_m: 0.05
  base_yaw_err_rms_deg: 2.0
