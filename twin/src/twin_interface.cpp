#include "walkex/twin/twin_interface.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "walkex/common/check.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/errors.hpp"
#include "walkex/model/kinematics.hpp"

namespace walkex::twin {

TwinInterface::TwinInterface(const model::Model& model, const model::MachineConfig& machine,
                             const terrain::Terrain& terrain, TwinOptions options)
    : model_(model),
      options_(options),
      sim_(model, terrain, options.simulation),
      rng_(options.sensors.seed),
      gnss_data_(model) {
  turn_joint_ = model.jointId("TURN");
  const double dt = sim_.timeStep();
  const int nj = model.nJoints();
  // The smallest inertia each joint can move: what the seals' bristle damping is tuned for.
  const Eigen::VectorXd lightest = model::lightestJointInertias(model);
  servo_gain_ = oil_stiffness_ = Eigen::VectorXd::Zero(nj);
  for (const model::Joint& j : model.joints()) {
    const model::JointActuation* a = machine.find(j.name);
    if (!a)
      model::throwModelError(machine.source, 0, "joints",
                             "expected an entry for joint '" + j.name + "'");
    const bool torque = j.mode == model::ActuationMode::kTorque;
    is_torque_.push_back(torque);
    const double inertia = lightest[j.index];
    TorqueActuatorParams tp =
        torque ? torqueActuatorParams(*a, machine.source) : TorqueActuatorParams{};
    tp.inertia = inertia;
    VelocityActuatorParams vp =
        torque ? VelocityActuatorParams{} : velocityActuatorParams(*a, machine.source);
    if (!options.actuators.empty()) {
      WALKEX_CHECK_SIZE(static_cast<int>(options.actuators.size()), nj);
      try {
        if (torque)
          tp = varied(tp, options.actuators[j.index]);
        else
          vp = varied(vp, options.actuators[j.index]);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("joint " + j.name + "'s actuator: " + e.what());
      }
    }
    torque_.emplace_back(tp, dt);
    velocity_.emplace_back(vp, dt);
    // A hydraulic motor is a positive-displacement machine: its shaft turns with the oil it is
    // fed, held to that volume by the oil column's stiffness. Both gains are the stiffest that
    // explicit integration at the physics rate keeps well damped (rate 0.2/dt, ω ≈ 63 rad/s) for
    // the lightest inertia the joint can see; scaled by M_kk instead, TURN (M_kk 9× its
    // 1/(M⁻¹)_kk) chattered at its effort limit and slewed away.
    servo_gain_[j.index] = 0.2 / dt * inertia;
    oil_stiffness_[j.index] = 4.0 / dt * inertia;
  }
  command_ = applied_ = pressure_ = fed_angle_ = Eigen::VectorXd::Zero(nj);
  // The ring holds the newest snapshot and as many older ones as the largest latency needs.
  latency_steps_ =
      std::max(0, static_cast<int>(std::lround(options.sensors.config.joints.latency_s / dt)));
  const int extra =
      std::max(0, static_cast<int>(std::lround(options.sensors.max_extra_latency_s / dt)));
  history_.resize(latency_steps_ + extra + 1);
  dropped_.assign(nj, false);
  encoder_offset_ = Eigen::VectorXd::Zero(nj);
  stuck_.assign(nj, false);
  const model::SensorConfig& sc = options.sensors.config;
  for (size_t a = 0; a < sc.gnss.antennas.size(); ++a) {
    if (!model.hasFrame(sc.gnss.antennas[a].frame))
      model::throwModelError(
          sc.source, 0, "gnss.antennas[" + std::to_string(a) + "].frame",
          "expected a frame of the model, got '" + sc.gnss.antennas[a].frame + "'");
    antenna_frames_.push_back(model.frameId(sc.gnss.antennas[a].frame));
  }
  if (antenna_frames_.size() > static_cast<size_t>(interface::GnssSample::kMaxAntennas))
    model::throwModelError(sc.source, 0, "gnss.antennas", "expected at most two antennas");
  // Each run's turn-on biases, drawn once from the seed.
  const auto draw = [&](double sigma) {
    return Eigen::Vector3d(sigma * normal_(rng_), sigma * normal_(rng_), sigma * normal_(rng_));
  };
  chassis_gyro_bias_ = draw(sc.imus.chassis.gyro_bias);
  chassis_accel_bias_ = draw(sc.imus.chassis.accelerometer_bias);
  cabin_gyro_bias_ = draw(sc.imus.cabin.gyro_bias);
  cabin_accel_bias_ = draw(sc.imus.cabin.accelerometer_bias);
  reset(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nu()));
}

void TwinInterface::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                          const Eigen::VectorXd* efforts,
                          const std::array<WheelSoilContact, Simulation::kWheels>* soil) {
  WALKEX_CHECK_SIZE(q.size(), model_.nq());
  WALKEX_CHECK_SIZE(u.size(), model_.nu());
  WALKEX_THROW_UNLESS(q.allFinite() && u.allFinite(), "a non-finite state");
  WALKEX_THROW_UNLESS(efforts == nullptr || efforts->size() == model_.nJoints(),
                      "efforts: one per joint, " + std::to_string(model_.nJoints()));
  sim_.setState(q, u);
  if (soil) sim_.setSoilStates(*soil);
  command_.setZero();
  applied_.setZero();
  pressure_.setZero();
  for (size_t k = 0; k < torque_.size(); ++k) {
    const double held = (efforts && is_torque_[k]) ? (*efforts)[k] : 0.0;
    torque_[k].reset(held);
    command_[k] = pressure_[k] = held;
  }
  for (auto& a : velocity_) a.reset();
  // A displacement drive that holds an effort has its oil compressed by it: fed that much ahead
  // of the shaft, so a standing machine's wheels hold it from the first step instead of rolling
  // back until the oil takes the load.
  for (const model::Joint& j : model_.joints()) {
    const int k = j.index;
    const bool holds = efforts && !is_torque_[k] && oil_stiffness_[k] > 0.0;
    const double held = holds ? std::clamp((*efforts)[k], -j.limits.effort, j.limits.effort) : 0.0;
    fed_angle_[k] = q[j.q_index] + (holds ? held / oil_stiffness_[k] : 0.0);
    if (!is_torque_[k]) applied_[k] = pressure_[k] = held;
  }
  q_ = q;
  u_ = u;
  const size_t window = std::max<size_t>(
      1, static_cast<size_t>(
             std::lround(options_.sensors.config.imus.averaging_window_s / sim_.timeStep())));
  imu_velocity_.assign(window + 1, u.head<3>());
  imu_rate_.assign(window, u.segment<3>(3));
  const model::Joint& turn = model_.joint(turn_joint_);
  const Eigen::Vector3d cabin_rate =
      Eigen::AngleAxisd(q[turn.q_index], Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() *
          u.segment<3>(3) +
      u[turn.u_index] * Eigen::Vector3d::UnitZ();
  cabin_rate_.assign(window, cabin_rate);
  imu_head_ = imu_rate_head_ = 0;
  for (auto& s : history_) {
    s.stamp = sim_.time();
    s.q = q;
    s.u = u;
    s.effort = pressure_;  // the held pressures are what the sensors read from the start
    s.specific_force =
        -(model::baseQuaternion(q).toRotationMatrix().transpose() * model_.gravity());
    s.angular_rate = u.segment<3>(3);
    s.cabin_rate = cabin_rate;
  }
  next_gnss_ = sim_.time();
  gnss_ = {};
}

void TwinInterface::write(const interface::Command& command) {
  WALKEX_CHECK_SIZE(command.value.size(), model_.nJoints());
  command_ = command.value;
}

void TwinInterface::physicsStep() {
  for (const model::Joint& j : model_.joints()) {
    const int k = j.index;
    const double v = u_[j.u_index];
    if (stuck_[k]) {  // hydraulic lock: the trapped oil holds the joint where it stuck
      applied_[k] = displacementDrive(k, 0.0, j.limits.effort);
      continue;
    }
    if (is_torque_[k]) {
      applied_[k] = torque_[k].step(command_[k], v);
      pressure_[k] = torque_[k].pressureTorque();
    } else {
      // The controller's calibration turns the speed command into valve current; the true map
      // and the drive's lag decide the flow; the motor turns with it up to its effort limit.
      const double current = VelocityActuator::valveCurrent(command_[k], j.limits.velocity);
      const double speed = velocity_[k].step(current, applied_[k]);
      applied_[k] = displacementDrive(k, speed, j.limits.effort);
      pressure_[k] = applied_[k];
    }
  }
  sim_.setJointEfforts(applied_);
  sim_.step();
  sim_.state(q_, u_);
  record();
}

double TwinInterface::displacementDrive(int k, double speed, double effort_limit) {
  const int qi = model_.joints()[k].q_index, ui = model_.joints()[k].u_index;
  fed_angle_[k] += speed * sim_.timeStep();
  const double wanted =
      oil_stiffness_[k] * (fed_angle_[k] - q_[qi]) + servo_gain_[k] * (speed - u_[ui]);
  const double effort = std::clamp(wanted, -effort_limit, effort_limit);
  // At the relief pressure the flow goes over the relief valve, not into the motor: the shaft
  // stalls and the fed volume stops running ahead of it.
  if (effort != wanted)
    fed_angle_[k] = q_[qi] + (effort - servo_gain_[k] * (speed - u_[ui])) / oil_stiffness_[k];
  return effort;
}

void TwinInterface::record() {
  Snapshot& s = history_[head_];
  head_ = (head_ + 1) % history_.size();
  s.stamp = sim_.time();
  s.q = q_;
  s.u = u_;
  s.effort = pressure_;
  // IMUs: the mean acceleration over the window (its velocity change) less gravity, in the base
  // frame, and the mean rate. Sampling the physics' 1 kHz contact vibration instead would alias
  // it into the 100 Hz output far above any MEMS IMU's specified noise.
  const Eigen::Matrix3d R = model::baseQuaternion(q_).normalized().toRotationMatrix();
  const size_t window = imu_rate_.size();  // physics steps
  imu_head_ = (imu_head_ + 1) % imu_velocity_.size();
  imu_velocity_[imu_head_] = u_.head<3>();
  imu_rate_head_ = (imu_rate_head_ + 1) % window;
  imu_rate_[imu_rate_head_] = u_.segment<3>(3);
  // The cabin's own rate (in the cabin frame): the chassis rate turned by TURN, plus its slew.
  const model::Joint& turn = model_.joint(turn_joint_);
  cabin_rate_[imu_rate_head_] =
      Eigen::AngleAxisd(q_[turn.q_index], Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() *
          u_.segment<3>(3) +
      u_[turn.u_index] * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d v_oldest = imu_velocity_[(imu_head_ + 1) % imu_velocity_.size()];
  const Eigen::Vector3d a =
      (u_.head<3>() - v_oldest) / (static_cast<double>(window) * sim_.timeStep());
  s.specific_force = R.transpose() * (a - model_.gravity());
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_cabin = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < window; ++k) {
    w += imu_rate_[k];
    w_cabin += cabin_rate_[k];
  }
  s.angular_rate = w / static_cast<double>(window);
  s.cabin_rate = w_cabin / static_cast<double>(window);
  if (gnss_outage_) {
    gnss_.valid = false;
  } else if (sim_.time() + 1e-12 >= next_gnss_) {
    const model::SensorConfig& sc = options_.sensors.config;
    model::forwardKinematics(model_, gnss_data_, q_);
    gnss_.antennas = static_cast<int>(antenna_frames_.size());
    for (size_t i = 0; i < antenna_frames_.size(); ++i) {
      const int f = antenna_frames_[i];
      gnss_.position[i] =
          gnss_data_.p_frame[f] + gnss_data_.R_frame[f] * sc.gnss.antennas[i].position +
          sc.gnss.noise_m * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
    }
    gnss_.position[0] += gnss_outlier_;
    gnss_outlier_.setZero();
    gnss_.stamp = sim_.time();
    gnss_.valid = true;
    next_gnss_ += 1.0 / sc.gnss.rate_hz;
  }
}

void TwinInterface::advance(double dt) {
  const int steps = std::max(1, static_cast<int>(std::lround(dt / sim_.timeStep())));
  for (int k = 0; k < steps; ++k) physicsStep();
}

void TwinInterface::setSensorDropout(int joint, bool dropped) { dropped_.at(joint) = dropped; }
void TwinInterface::setGnssOutage(bool outage) { gnss_outage_ = outage; }
void TwinInterface::injectGnssOutlier(const Eigen::Vector3d& offset) { gnss_outlier_ = offset; }
void TwinInterface::setActuatorStuck(int joint, bool stuck) {
  // Locking or releasing, the drive starts from where the shaft is.
  if (stuck != stuck_.at(joint)) fed_angle_[joint] = q_[model_.joints().at(joint).q_index];
  stuck_.at(joint) = stuck;
}
void TwinInterface::setActuatorStrength(int joint, double scale) {
  torque_.at(joint).setStrength(scale);
  velocity_.at(joint).setStrength(scale);
}
void TwinInterface::setEncoderOffset(int joint, double offset) {
  WALKEX_THROW_UNLESS(joint >= 0 && joint < encoder_offset_.size(),
                      "no joint " + std::to_string(joint));
  WALKEX_THROW_UNLESS(std::isfinite(offset), "a non-finite encoder offset");
  encoder_offset_[joint] = offset;
}
void TwinInterface::setImuDropout(bool cabin, bool dropped) {
  (cabin ? cabin_imu_dropped_ : chassis_imu_dropped_) = dropped;
}
void TwinInterface::setExtraLatency(double seconds) {
  const int extra = static_cast<int>(std::lround(seconds / sim_.timeStep()));
  const int max_extra = static_cast<int>(history_.size()) - 1 - latency_steps_;
  if (extra < 0 || extra > max_extra)
    throw std::invalid_argument("TwinInterface::setExtraLatency: expected 0 … max_extra_latency_s");
  extra_steps_ = extra;
}

void TwinInterface::read(interface::Measurement& out) {
  // The snapshot `latency` old: the newest is just behind head_.
  const int n = static_cast<int>(history_.size());
  const int back = latency_steps_ + extra_steps_;
  const Snapshot& s = history_[((static_cast<int>(head_) - 1 - back) % n + n) % n];
  const model::SensorConfig& so = options_.sensors.config;
  const int nj = model_.nJoints();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.stamp = s.stamp;
  out.joint_position.resize(nj);
  out.joint_velocity.resize(nj);
  out.joint_effort.resize(nj);
  for (const model::Joint& j : model_.joints()) {
    const int k = j.index;
    if (dropped_[k]) {
      out.joint_position[k] = out.joint_velocity[k] = out.joint_effort[k] = nan;
      continue;
    }
    if (j.has_encoder) {
      out.joint_position[k] =
          s.q[j.q_index] + so.joints.encoder_noise * normal_(rng_) + encoder_offset_[k];
      out.joint_velocity[k] = s.u[j.u_index] + so.joints.encoder_velocity_noise * normal_(rng_);
    } else {
      out.joint_position[k] = out.joint_velocity[k] = nan;  // no wheel encoders
    }
    out.joint_effort[k] =
        is_torque_[k] ? s.effort[k] + so.joints.effort_noise * j.limits.effort * normal_(rng_)
                      : nan;
  }
  const auto noise = [&](double sigma) {
    return Eigen::Vector3d(sigma * normal_(rng_), sigma * normal_(rng_), sigma * normal_(rng_));
  };
  out.chassis_imu.angular_velocity =
      s.angular_rate + chassis_gyro_bias_ + noise(so.imus.chassis.gyro_noise);
  out.chassis_imu.specific_force =
      s.specific_force + chassis_accel_bias_ + noise(so.imus.chassis.accelerometer_noise);
  out.chassis_imu.valid = true;
  // Cabin IMU, turned by TURN: its rate is the chassis rate seen in the cabin frame plus the slew
  // rate (averaged like the chassis one); its specific force is the chassis one rotated
  // (lever-arm accelerations left out).
  const model::Joint& turn = model_.joint(turn_joint_);
  const Eigen::Matrix3d R_turn =
      Eigen::AngleAxisd(s.q[turn.q_index], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.cabin_imu.angular_velocity =
      s.cabin_rate + cabin_gyro_bias_ + noise(so.imus.cabin.gyro_noise);
  out.cabin_imu.specific_force = R_turn.transpose() * s.specific_force + cabin_accel_bias_ +
                                 noise(so.imus.cabin.accelerometer_noise);
  out.cabin_imu.valid = true;
  // A stopped IMU: the noise is drawn all the same, so the other sensors' noise stays the same.
  for (auto [dropped, imu] : {std::pair{chassis_imu_dropped_, &out.chassis_imu},
                              std::pair{cabin_imu_dropped_, &out.cabin_imu}})
    if (dropped) {
      imu->angular_velocity.setConstant(nan);
      imu->specific_force.setConstant(nan);
      imu->valid = false;
    }
  out.gnss = gnss_;
  out.true_q = q_;
  out.true_u = u_;
}

}  // namespace walkex::twin
