# Nightly model-mismatch sweep: drive_over_bump (8 m at 0.5 m/s, an unmapped 0.15 m bump under
# the LF wheel) on a twin that is not the controller's machine. Each sample builds its twin from
# the nominal one with the cabin up to 15 % heavier and its CoM up to 0.3 m off, up to 1.5 t in
# the shovel, the legs' and the wheels' hydraulics slower and their valves off, tyres worn or soft,
# and noisier sensors; the controller, estimator and planner keep the nominal machine. The run
# lasts until the drive has stopped and 3 s more.
scenario: ../scenarios/drive_over_bump.yaml
samples: 100
seed: 20261225
timeout_s: 300
set:
  duration_s: auto
  twin.links.CABIN.com_offset_m: [0, 0, 0]
vary:
  twin.links.CABIN.mass_scale: !Uniform {min: 0.95, max: 1.15}
  twin.links.CABIN.com_offset_m[0]: !Uniform {min: -0.3, max: 0.3}
  twin.links.CABIN.com_offset_m[1]: !Uniform {min: -0.1, max: 0.1}
  twin.payload.mass_kg: !Uniform {min: 0, max: 1500}
  twin.actuators.legs.dead_time_scale: !Uniform {min: 0.8, max: 1.6}
  twin.actuators.legs.time_constant_scale: !Uniform {min: 0.8, max: 1.6}
  twin.actuators.legs.friction_scale: !Uniform {min: 0.5, max: 2.0}
  twin.actuators.legs.flow_limit_scale: !Uniform {min: 0.8, max: 1.1}
  twin.actuators.wheels.gain_error: !Gaussian {mean: 0, stddev: 0.05, min: -0.15, max: 0.15}
  twin.actuators.wheels.dead_band: !Uniform {min: 0, max: 0.05}
  twin.wheel_radius_error_m.all: !Uniform {min: -0.02, max: 0.01}
  twin.sensors.noise_scale: !Uniform {min: 1, max: 2}
