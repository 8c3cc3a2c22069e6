# The planner's step turn (issue [planner]): turn on the spot by 30° stepping LH, LF, RH, RF, each
# leg lifted 0.15 m while the other three carry the machine (the CoM kept 0.3 m inside their
# triangle); planned on the map, tracked by the WBC.
terrain: ../terrain/flat_firm.yaml
seed: 1
duration_s: 50
reference: {type: plan_step, turn_deg: 30, clearance_m: 0.15, start_delay_s: 1.0}
pass:
  base_xy_err_rms_m: 0.05
  base_yaw_err_rms_deg: 2.0
