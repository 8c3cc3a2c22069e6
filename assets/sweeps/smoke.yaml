# The CI-sized sweep the test suite runs (well under 2 minutes on 2 cores): drive_over_bump with
# the bump's height and lateral position and the speed drawn, each sample on its own terrain
# seed, over both controllers.
scenario: drive_over_bump
samples: 4
seed: 7
vary:
  terrain.features[0].height: !Uniform {min: 0.0, max: 0.2}
  terrain.features[0].position[1]: !Uniform {min: -1.62, max: 1.62}
  reference.speed_mps: !Gaussian {mean: 0.5, stddev: 0.15, min: 0.3, max: 0.7}
grid:
  controller: [wbc, joint-pd]
