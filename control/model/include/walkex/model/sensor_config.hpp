// sensors.yaml: HEAP's sensors — where they sit, how fast they sample and how noisy they are.
// One file for both sides: the twin simulates these sensors, and the state estimator takes the
// same figures as its noise model, so the two cannot drift apart.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walkex/common/config/field.hpp"

namespace walkex::model {

struct ImuConfig {
  double gyro_noise = 0.0;           ///< rad/s, σ per sample
  double accelerometer_noise = 0.0;  ///< m/s², σ per sample
  double gyro_bias = 0.0;            ///< rad/s, σ of the constant bias each run draws
  double accelerometer_bias = 0.0;   ///< m/s², σ of the constant bias each run draws
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(gyro_noise).in(0.0, 1.0).units("rad/s").doc("σ per sample"));
    a(WALKEX_FIELD(accelerometer_noise).in(0.0, 10.0).units("m/s²").doc("σ per sample"));
    a(WALKEX_FIELD(gyro_bias).in(0.0, 1.0).units("rad/s").doc("σ of the bias each run draws"));
    a(WALKEX_FIELD(accelerometer_bias)
          .in(0.0, 10.0)
          .units("m/s²")
          .doc("σ of the bias each run draws"));
  }
};

struct GnssAntenna {
  std::string frame;                                   ///< model frame it is mounted on
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< lever arm in that frame, m
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(frame).doc("model frame the antenna is mounted on"));
    a(WALKEX_FIELD(position).in(-20.0, 20.0).units("m").doc("lever arm in that frame"));
  }
};

/// What the state estimator assumes beyond the sensors' own noise: how the biases wander, how
/// well a stance wheel obeys its rolling constraint, the outlier gates.
struct EstimatorConfig {
  double gyro_bias_walk = 1e-5;                ///< rad/s per √s
  double accelerometer_bias_walk = 1e-4;       ///< m/s² per √s
  double wheel_lateral_velocity_noise = 0.05;  ///< m/s, σ: side slip, tyre and soil compliance
  double wheel_normal_velocity_noise = 0.05;   ///< m/s, σ: sinkage, terrain the wheel climbs
  /// The ground slip the filter estimates (the wheels sliding sideways together): σ, m/s, and its
  /// correlation time, s.
  double ground_slip_velocity_noise = 0.3;
  double ground_slip_time_s = 2.0;
  double gnss_gate_chi2 = 16.27;   ///< per antenna fix (3 dof)
  double wheel_gate_chi2 = 10.83;  ///< per stance-wheel row (1 dof)
  /// Every fix rejected this long: release (TwoStateFilter).
  double gnss_lockout_s = std::numeric_limits<double>::infinity();
  int iterations = 2;        ///< Gauss–Newton iterations per step
  double alignment_s = 1.0;  ///< start-up alignment: standing still this long
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(gyro_bias_walk).in(0.0, 1.0).units("rad/s/√s"));
    a(WALKEX_FIELD(accelerometer_bias_walk).in(0.0, 1.0).units("m/s²/√s"));
    a(WALKEX_FIELD(wheel_lateral_velocity_noise)
          .in(1e-4, 10.0)
          .units("m/s")
          .doc("σ of a stance wheel's side slip"));
    a(WALKEX_FIELD(wheel_normal_velocity_noise)
          .in(1e-4, 10.0)
          .units("m/s")
          .doc("σ of a stance wheel's velocity into the ground"));
    a(WALKEX_FIELD(ground_slip_velocity_noise)
          .in(1e-4, 10.0)
          .optional()
          .units("m/s")
          .doc("σ of the stance wheels' common side slip (a slide down a slope)"));
    a(WALKEX_FIELD(ground_slip_time_s)
          .in(1e-2, 1e4)
          .optional()
          .units("s")
          .doc("how long a side slip lasts (its correlation time)"));
    a(WALKEX_FIELD(gnss_gate_chi2).in(1.0, 1e6).doc("χ² gate per antenna fix (3 dof)"));
    a(WALKEX_FIELD(wheel_gate_chi2).in(1.0, 1e6).doc("χ² gate per stance-wheel row (1 dof)"));
    a(WALKEX_FIELD(gnss_lockout_s)
          .in(0.0, 1e4)
          .optional()
          .doc("every fix rejected this long: the gate is released"));
    a(WALKEX_FIELD(iterations).in(1, 10).doc("Gauss–Newton iterations per step"));
    a(WALKEX_FIELD(alignment_s).in(0.0, 60.0).doc("start-up alignment: standing still this long"));
  }
};

struct SensorConfig {
  std::string source;
  /// Joint sensors (encoders; pressure-derived efforts on torque joints).
  struct Joints {
    double latency_s = 0.0;
    double encoder_noise = 0.0;           ///< rad or m, σ
    double encoder_velocity_noise = 0.0;  ///< rad/s or m/s, σ
    double effort_noise = 0.0;            ///< σ as a fraction of the joint's effort limit
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(latency_s).in(0.0, 1.0).doc("age of every joint and IMU sample"));
      a(WALKEX_FIELD(encoder_noise).in(0.0, 1.0).units("rad or m").doc("σ"));
      a(WALKEX_FIELD(encoder_velocity_noise).in(0.0, 10.0).units("rad/s or m/s").doc("σ"));
      a(WALKEX_FIELD(effort_noise).in(0.0, 1.0).doc("σ as a fraction of the effort limit"));
    }
  } joints;
  /// IMUs: the chassis one on BASE, the cabin one on CABIN (turned by TURN); same latency as the
  /// joint sensors.
  struct Imus {
    double averaging_window_s = 0.01;  ///< both output the mean over it (decimation filter)
    ImuConfig chassis, cabin;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(averaging_window_s)
            .in(1e-4, 1.0)
            .doc("both IMUs output the mean over this window"));
      a(WALKEX_FIELD(chassis));
      a(WALKEX_FIELD(cabin));
    }
  } imus;
  /// RTK-GNSS: antenna positions in I at a fixed rate, one or two antennas (two give heading).
  struct Gnss {
    double rate_hz = 10.0;
    double noise_m = 0.0;  ///< σ per axis
    std::vector<GnssAntenna> antennas;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(rate_hz).in(0.1, 100.0));
      a(WALKEX_FIELD(noise_m).in(0.0, 10.0).doc("σ per axis"));
      a(WALKEX_FIELD(antennas).doc("one or two antennas (two give heading)"));
    }
    void validate(const config::Validation& v) const {
      v.require(!antennas.empty() && antennas.size() <= 2, "antennas",
                "expected a list of one or two antennas");
    }
  } gnss;
  EstimatorConfig estimator;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(joints));
    a(WALKEX_FIELD(imus));
    a(WALKEX_FIELD(gnss));
    a(WALKEX_FIELD(estimator));
  }
};

/// Parses sensors.yaml text; `source` names it in errors. Throws ConfigError (file, line, field).
SensorConfig parseSensorConfig(const std::string& yaml_text, const std::string& source);
SensorConfig loadSensorConfig(const std::string& path);
/// assets/heap/sensors.yaml
std::string defaultSensorPath();

}  // namespace walkex::model
