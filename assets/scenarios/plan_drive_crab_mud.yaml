# plan_drive_crab in an unmapped mud patch with a bump (terrain mud_bump.yaml: the map is flat):
# planned on the map from where the machine stands, tracked by the WBC. Crab
# steering should emerge on its own.
terrain: ../terrain/mud_bump.yaml
seed: 1
duration_s: 26  # the plan takes 11.8 s with its start delay; paced in the mud it ends up to 10 s late (over the CAN bus)
reference: {type: plan_drive, forward_m: 3.0, left_m: 2.0, turn_deg: 0.0, start_delay_s: 1.0}
pass:
  base_xy_err_rms_m: 0.05
  base_yaw_err_rms_deg: 2.0
