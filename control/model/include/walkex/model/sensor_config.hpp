// sensors.yaml: HEAP's sensors — where they sit, how fast they sample and how noisy they are.
// One file for both sides: the twin simulates these sensors, and the state estimator takes the
// same figures as its noise model, so the two cannot drift apart.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace walkex::model {

struct ImuConfig {
  double gyro_noise = 0.0;           ///< rad/s, σ per sample
  double accelerometer_noise = 0.0;  ///< m/s², σ per sample
  double gyro_bias = 0.0;            ///< rad/s, σ of the constant bias each run draws
  double accelerometer_bias = 0.0;   ///< m/s², σ of the constant bias each run draws
};

struct GnssAntenna {
  std::string frame;                                   ///< model frame it is mounted on
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< lever arm in that frame, m
};

/// What the state estimator assumes beyond the sensors' own noise: how the biases wander, how
/// well a stance wheel obeys its rolling constraint, the outlier gates.
struct EstimatorConfig {
  double gyro_bias_walk = 1e-5;           ///< rad/s per √s
  double accelerometer_bias_walk = 1e-4;  ///< m/s² per √s
  double wheel_lateral_velocity = 0.05;   ///< m/s, σ: side slip, tyre and soil compliance
  double wheel_normal_velocity = 0.05;    ///< m/s, σ: sinkage, terrain the wheel climbs
  double gnss_gate_chi2 = 16.27;          ///< per antenna fix (3 dof)
  double wheel_gate_chi2 = 10.83;         ///< per stance-wheel row (1 dof)
  double gnss_lockout_s =
      std::numeric_limits<double>::infinity();  ///< every fix rejected this long: release
                                                ///< (TwoStateFilter)
  int iterations = 2;                           ///< Gauss–Newton iterations per step
  double alignment_s = 1.0;                     ///< start-up alignment: standing still this long
};

struct SensorConfig {
  std::string source;
  // Joint sensors (encoders; pressure-derived efforts on torque joints).
  double joint_latency_s = 0.0;
  double encoder_noise = 0.0;           ///< rad or m, σ
  double encoder_velocity_noise = 0.0;  ///< rad/s or m/s, σ
  double effort_noise = 0.0;            ///< σ as a fraction of the joint's effort limit
  // IMUs: the chassis one on BASE, the cabin one on CABIN (turned by TURN); same latency as the
  // joint sensors.
  ImuConfig chassis_imu, cabin_imu;
  double imu_averaging_window_s =
      0.01;  ///< both IMUs output the mean over this window (their decimation filter)
  // RTK-GNSS: antenna positions in I at a fixed rate, one or two antennas (two give heading).
  double gnss_rate_hz = 10.0;
  double gnss_noise = 0.0;  ///< m, σ per axis
  std::vector<GnssAntenna> antennas;
  EstimatorConfig estimator;
};

/// Parses sensors.yaml text; `source` names it in errors. Throws ModelError (file, line, field).
SensorConfig parseSensorConfig(const std::string& yaml_text, const std::string& source);
SensorConfig loadSensorConfig(const std::string& path);
/// assets/heap/sensors.yaml
std::string defaultSensorPath();

}  // namespace walkex::model
