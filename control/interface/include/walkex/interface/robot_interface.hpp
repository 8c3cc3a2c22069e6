// What the control stack exchanges with a machine — the twin in-process, the twin behind a CAN
// bus, or the real machine — so that the same controller drives all three.
//
// Vectors are indexed like Model::joints(). SI units. A joint without an encoder (the wheels)
// reports NaN for position and velocity: nothing may read a wheel speed.
#pragma once

#include <array>

#include <Eigen/Core>

#include "walkex/model/model.hpp"

namespace walkex::interface {

struct ImuSample {
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s, in the IMU's frame
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();    ///< m/s², accelerometer reading
  bool valid = false;
};

/// RTK-GNSS fix of the machine's antennas (sensors.yaml lists them, one or two, on the cabin).
struct GnssSample {
  static constexpr int kMaxAntennas = 2;
  std::array<Eigen::Vector3d, kMaxAntennas> position{Eigen::Vector3d::Zero(),
                                                     Eigen::Vector3d::Zero()};  ///< in I, m
  int antennas = 0;    ///< how many of `position` are used
  double stamp = 0.0;  ///< when it was measured, s
  bool valid = false;  ///< false during an outage
};

struct Measurement {
  double stamp = 0.0;              ///< when the joint sensors were sampled, s
  Eigen::VectorXd joint_position;  ///< rad or m; NaN without an encoder
  Eigen::VectorXd joint_velocity;  ///< from the encoders; NaN without one
  Eigen::VectorXd joint_effort;    ///< from cylinder pressures on torque joints; NaN elsewhere
  ImuSample chassis_imu, cabin_imu;
  GnssSample gnss;
  /// Ground truth for metrics and the `truth` estimator only (empty on the real machine).
  Eigen::VectorXd true_q, true_u;

  /// Sized for a model, everything NaN / invalid.
  explicit Measurement(const model::Model& model = model::Model());
};

/// Per joint a value in the joint's actuation mode (machine.yaml): N·m or N for torque joints,
/// rad/s or m/s for velocity joints. Held by the machine until the next command.
struct Command {
  Eigen::VectorXd value;

  explicit Command(const model::Model& model = model::Model());
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  virtual const model::Model& model() const = 0;
  /// The latest measurement (sensor latency included).
  virtual void read(Measurement& out) = 0;
  /// Sends a command; it is held until the next one.
  virtual void write(const Command& command) = 0;
  /// Lets `dt` seconds pass: the twin simulates them; hardware waits for them.
  virtual void advance(double dt) = 0;
  virtual double time() const = 0;
};

}  // namespace walkex::interface
