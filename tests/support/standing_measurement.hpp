// A machine standing still at its nominal posture, as its sensors would report it without noise:
// the encoders, both IMUs reading gravity, both antennas where the kinematics put them. For the
// estimator's unit tests.
#pragma once

#include <array>
#include <utility>

#include "walkex/interface/reference.hpp"
#include "walkex/interface/robot_interface.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/model.hpp"
#include "walkex/model/sensor_config.hpp"

namespace walkex::test {

/// `q` is the true configuration (base at q.head<7>()); the stamps are left to the caller.
inline interface::Measurement standingMeasurement(const model::Model& m,
                                                  const model::SensorConfig& sensors,
                                                  const Eigen::VectorXd& q) {
  model::Data data(m);
  model::forwardKinematics(m, data, q, Eigen::VectorXd::Zero(m.nu()));
  interface::Measurement meas(m);
  for (const model::Joint& j : m.joints()) {
    if (!j.has_encoder) continue;
    meas.joint_position[j.index] = q[j.q_index];
    meas.joint_velocity[j.index] = 0.0;
  }
  meas.chassis_imu.specific_force = meas.cabin_imu.specific_force = Eigen::Vector3d(0, 0, 9.81);
  meas.chassis_imu.angular_velocity = meas.cabin_imu.angular_velocity = Eigen::Vector3d::Zero();
  meas.chassis_imu.valid = meas.cabin_imu.valid = true;
  meas.gnss.antennas = static_cast<int>(sensors.gnss.antennas.size());
  for (size_t a = 0; a < sensors.gnss.antennas.size(); ++a) {
    const int f = m.frameId(sensors.gnss.antennas[a].frame);
    meas.gnss.position[a] = data.p_frame[f] + data.R_frame[f] * sensors.gnss.antennas[a].position;
  }
  meas.gnss.valid = true;
  return meas;
}

/// The estimator tests' common rig: HEAP's model and sensors, standing level at 0.9 m, its
/// sensors sampled at 100 Hz with a fix every tenth sample.
struct StandingMachine {
  model::Model model;
  model::SensorConfig sensors;
  Eigen::VectorXd q;
  interface::Measurement meas;
  std::array<bool, interface::kLegs> stance{true, true, true, true};
  static constexpr double kDt = 0.01;

  StandingMachine(model::Model m, model::SensorConfig s)
      : model(std::move(m)),
        sensors(std::move(s)),
        q(standingQ(model)),
        meas(standingMeasurement(model, sensors, q)) {}
  /// Stamps sample k; true when it brings a fresh fix.
  bool sample(int k) {
    meas.stamp = kDt * k;
    const bool fix = k % 10 == 0;
    if (fix) meas.gnss.stamp = meas.stamp;
    return fix;
  }

 private:
  static Eigen::VectorXd standingQ(const model::Model& m) {
    Eigen::VectorXd q = m.nominalConfiguration();
    q[2] = 0.9;
    return q;
  }
};

}  // namespace walkex::test
