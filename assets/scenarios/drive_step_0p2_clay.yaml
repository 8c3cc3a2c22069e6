# [robustness] goal: the 0.2 m step in clay. Goal: climbed, or a controlled hold with heading
# error ≤ 5° and no slide beyond 0.2 m.
terrain: ../terrain/step_edge_0p2_clay.yaml
seed: 1
duration_s: auto
reference: {type: drive_straight, speed_mps: 0.3, distance_m: 9.0, acceleration_mps2: 0.25, start_delay_s: 1.0}
# A stall (controller.yaml's reference_pace.hold_*) ends in a hold where the machine stands.
accept_stall: true
pass:
  base_yaw_err_max_deg: 5.0
  base_across_err_max_m: 0.2
