// The twin as a RobotInterface: commands go through the hydraulic actuator models into the
// simulation; measurements come out of sensor models with latency and seeded noise. The
// controller sees exactly what it would see on the machine: no wheel encoders, pressures instead
// of joint torques, IMUs and RTK-GNSS; plus a ground-truth channel for metrics.
//
// One instance, one thread; the same options and seed give bit-identical measurements.
// Keeps references to the model and the terrain. Not copyable.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "walkex/interface/robot_interface.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/machine_config.hpp"
#include "walkex/model/sensor_config.hpp"
#include "walkex/twin/hydraulic_actuators.hpp"
#include "walkex/twin/simulation.hpp"

namespace walkex::twin {

struct SensorOptions {
  /// Where the sensors sit and how noisy they are: assets/heap/sensors.yaml unless replaced.
  model::SensorConfig config = model::loadSensorConfig(model::defaultSensorPath());
  double max_extra_latency_s = 0.2;  ///< the most setExtraLatency() may add
  std::uint64_t seed = 1;            ///< noise, IMU biases
};

struct TwinOptions {
  SimulationOptions simulation;
  SensorOptions sensors;
  /// Per joint (Model::joints() order) the actuator built differently from machine.yaml's;
  /// empty: every one as machine.yaml says.
  std::vector<ActuatorVariation> actuators;
};

class TwinInterface : public interface::RobotInterface {
 public:
  TwinInterface(const model::Model& model, const model::MachineConfig& machine,
                const terrain::Terrain& terrain, TwinOptions options = {});
  TwinInterface(const TwinInterface&) = delete;
  TwinInterface& operator=(const TwinInterface&) = delete;

  /// Places the machine. Actuators start from rest, or, given per-joint efforts, with the torque
  /// joints' pressures already holding them (a machine that is standing, not just switched on);
  /// those efforts are also the held command until the first write(). Given the wheels' soil
  /// states of a settled machine (Simulation::soilStates), the tyres start holding it too.
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
             const Eigen::VectorXd* efforts = nullptr,
             const std::array<WheelSoilContact, Simulation::kWheels>* soil = nullptr);

  const model::Model& model() const override { return model_; }
  void read(interface::Measurement& out) override;
  void write(const interface::Command& command) override;
  void advance(double dt) override;
  double time() const override { return sim_.time(); }

  const Simulation& simulation() const { return sim_; }

  // --- fault hooks (take effect at once, until undone) ---
  /// A joint's sensors (encoder, pressure) report NaN.
  void setSensorDropout(int joint, bool dropped);
  /// No RTK fix: GNSS samples come invalid.
  void setGnssOutage(bool outage);
  /// The next GNSS fix of the first antenna is off by `offset` (an outlier: multipath, a wrong
  /// RTK ambiguity); the ones after it are fine again.
  void injectGnssOutlier(const Eigen::Vector3d& offset);
  /// A weak actuator delivers `scale` of its force (0: none at all).
  void setActuatorStrength(int joint, double scale);
  /// A stuck valve locks the joint hydraulically: it holds still whatever is commanded.
  void setActuatorStuck(int joint, bool stuck);
  /// More sensor latency, up to SensorOptions::max_extra_latency_s.
  void setExtraLatency(double seconds);
  /// A joint's encoder reads `offset` (rad or m) more than the joint is at (a slipped or
  /// miscalibrated encoder); 0 undoes it.
  void setEncoderOffset(int joint, double offset);
  /// An IMU stops: its samples come invalid (NaN).
  void setImuDropout(bool cabin, bool dropped);
  /// The efforts the actuators applied in the last physics step (per joint).
  const Eigen::VectorXd& appliedEfforts() const { return applied_; }

 private:
  struct Snapshot {
    double stamp = 0.0;
    Eigen::VectorXd q, u, effort;
    Eigen::Vector3d specific_force =
        Eigen::Vector3d::Zero();  ///< IMU output: averaged over its window
    Eigen::Vector3d angular_rate = Eigen::Vector3d::Zero();  ///< IMU output: ω_IB (B), averaged
    Eigen::Vector3d cabin_rate =
        Eigen::Vector3d::Zero();  ///< cabin IMU: the cabin's rate (cabin frame), averaged
  };
  void physicsStep();
  void record();

  const model::Model& model_;
  TwinOptions options_;
  Simulation sim_;
  std::vector<TorqueActuator> torque_;      // per joint, used where the mode is torque
  std::vector<VelocityActuator> velocity_;  // per joint, used where the mode is velocity
  std::vector<bool> is_torque_;
  /// Velocity joints and locked valves: the shaft held to the oil fed so far (fed_angle_) by the
  /// oil column's stiffness and damping; the effort on the joint.
  double displacementDrive(int joint, double speed, double effort_limit);
  Eigen::VectorXd servo_gain_;     // drive damping, N·m·s/rad
  Eigen::VectorXd oil_stiffness_;  // oil-column stiffness, N·m/rad
  Eigen::VectorXd fed_angle_;      // where the oil fed so far puts the shaft
  Eigen::VectorXd command_, applied_, pressure_;
  Eigen::VectorXd q_, u_;
  std::vector<Snapshot> history_;  // ring buffer, one per physics step of latency
  // The IMUs average over their window (sensors.yaml imus.averaging_window_s), as a MEMS IMU's
  // decimation filter does: base velocity (I) and rate (B) of the last physics steps.
  std::vector<Eigen::Vector3d> imu_velocity_, imu_rate_, cabin_rate_;
  int turn_joint_ = -1;
  size_t imu_head_ = 0, imu_rate_head_ = 0;
  size_t head_ = 0;
  int latency_steps_ = 0, extra_steps_ = 0;
  std::vector<bool> dropped_, stuck_;
  Eigen::VectorXd encoder_offset_;
  bool chassis_imu_dropped_ = false, cabin_imu_dropped_ = false;
  bool gnss_outage_ = false;
  Eigen::Vector3d gnss_outlier_ = Eigen::Vector3d::Zero();  // added to the next fix of antenna 0
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double next_gnss_ = 0.0;
  interface::GnssSample gnss_;
  std::vector<int> antenna_frames_;
  model::Data gnss_data_;  // forward kinematics for the antenna lever arms
  Eigen::Vector3d chassis_gyro_bias_, chassis_accel_bias_, cabin_gyro_bias_, cabin_accel_bias_;
};

}  // namespace walkex::twin
