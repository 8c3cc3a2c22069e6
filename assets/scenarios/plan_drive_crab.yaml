# The planner's crab drive (issue [planner]): 3 m forward and 2 m left, heading kept, on flat
# firm ground; planned on the map from where the machine stands, tracked by the WBC. Crab
# steering should emerge on its own.
terrain: ../terrain/flat_firm.yaml
seed: 1
duration_s: 22
reference: {type: plan_drive, forward_m: 3.0, left_m: 2.0, turn_deg: 0.0, start_delay_s: 1.0}
pass:
  base_xy_err_rms_m: 0.05
  base_yaw_err_rms_deg: 2.0
