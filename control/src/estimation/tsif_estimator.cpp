#include "walkex/control/estimation/tsif_estimator.hpp"

#include <cmath>

#include "walkex/model/kinematics.hpp"

namespace walkex::control {

TsifEstimator::TsifEstimator(const model::Model& model, const model::SensorConfig& sensors, double wheel_radius)
    : model_(model), sensors_(sensors), radius_(wheel_radius), data_(model), q_(model.nominalConfiguration()),
      u_(Eigen::VectorXd::Zero(model.nu())) {
  for (const auto& a : sensors.antennas) antenna_frames_.push_back(model.frameId(a.frame));
  for (int l = 0; l < interface::kLegs; ++l)
    wheel_frames_[l] = model.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER");
}

void TsifEstimator::kinematics(const interface::Measurement& m) {
  // The joints from the encoders, the base at the origin and at rest: frames come out in B.
  q_.head<7>() << 0, 0, 0, 0, 0, 0, 1;
  u_.setZero();
  for (const model::Joint& j : model_.joints()) {
    const int i = j.u_index - 6;
    if (j.has_encoder && std::isfinite(m.joint_position[i])) q_[j.q_index] = m.joint_position[i];
    if (j.has_encoder && std::isfinite(m.joint_velocity[i])) u_[j.u_index] = m.joint_velocity[i];
  }
  model::forwardKinematics(model_, data_, q_, u_);
}

const interface::EstimatedState& TsifEstimator::update(const interface::Measurement& m,
                                                       const std::array<bool, interface::kLegs>& stance) {
  kinematics(m);
  std::vector<estimation::GnssPosition>& fixes = fixes_;
  fixes.clear();
  const bool fresh_fix = m.gnss.valid && m.gnss.stamp > last_gnss_;
  if (fresh_fix) {
    for (int a = 0; a < m.gnss.antennas && a < static_cast<int>(antenna_frames_.size()); ++a) {
      estimation::GnssPosition g;
      const int f = antenna_frames_[a];
      g.lever_B = data_.p_frame[f] + data_.R_frame[f] * sensors_.antennas[a].position;
      g.measured = m.gnss.position[a];
      fixes.push_back(g);
    }
  }
  if (!filter_) {  // start-up alignment while standing
    if (!fresh_fix || fixes.size() < 2 || !m.chassis_imu.valid) return out_;
    estimation::BaseState x0;
    const Eigen::Vector3d f = m.chassis_imu.specific_force.normalized();  // ≈ the up axis in B
    const double roll = std::atan2(f.y(), f.z()), pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
    const Eigen::Vector3d base_b = fixes[0].lever_B - fixes[1].lever_B, meas = fixes[0].measured - fixes[1].measured;
    const double yaw = std::atan2(meas.y(), meas.x()) - std::atan2(base_b.y(), base_b.x());
    x0.R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
               .toRotationMatrix();
    x0.r = fixes[0].measured - x0.R * fixes[0].lever_B;
    Eigen::Matrix<double, estimation::kErrorDim, 1> s;
    s << Eigen::Vector3d::Constant(0.05), Eigen::Vector3d::Constant(0.02), Eigen::Vector3d::Constant(0.05),
        Eigen::Vector3d::Constant(2e-3), Eigen::Vector3d::Constant(0.05);
    estimation::FilterNoise n;
    n.gyro = sensors_.chassis_imu.gyro_noise;
    n.accelerometer = sensors_.chassis_imu.accelerometer_noise;
    n.gnss = sensors_.gnss_noise;
    filter_ = std::make_unique<estimation::TwoStateFilter>(x0, Eigen::Matrix<double, 15, 15>(s.cwiseProduct(s).asDiagonal()), n);
    last_stamp_ = m.stamp;
    last_gnss_ = m.gnss.stamp;
  } else {
    const double dt = std::clamp(m.stamp - last_stamp_, 1e-4, 0.1);
    last_stamp_ = m.stamp;
    estimation::ImuPropagation imu;
    imu.dt = dt;
    imu.gyro = m.chassis_imu.angular_velocity;
    imu.specific_force = m.chassis_imu.specific_force;
    // A fix is as old as the GNSS stamp says: carried forward by the base velocity.
    if (fresh_fix) {
      const Eigen::Vector3d shift = filter_->state().v * std::max(0.0, m.stamp - m.gnss.stamp);
      for (auto& g : fixes) g.measured += shift;
      last_gnss_ = m.gnss.stamp;
    }
    std::vector<estimation::WheelKinematics>& wheels = wheels_;
    wheels.clear();
    const estimation::BaseState& x = filter_->state();
    for (int l = 0; l < interface::kLegs; ++l) {
      if (!stance[l]) continue;
      const int f = wheel_frames_[l];
      const Eigen::Vector3d down_B = x.R.transpose() * Eigen::Vector3d(0, 0, -1);
      const Eigen::Vector3d d = radius_ * down_B;
      const model::Vector6d tw = model::frameVelocity(model_, data_, f, model::ReferenceFrame::kWorldAligned);  // in B
      estimation::WheelKinematics w;
      w.point_B = data_.p_frame[f] + d;
      w.velocity_rel_B = tw.head<3>() + tw.tail<3>().cross(d);
      w.gyro = m.chassis_imu.angular_velocity;
      const Eigen::Vector3d axle_I = x.R * data_.R_frame[f].col(1);
      w.lateral_I = Eigen::Vector3d(axle_I.x(), axle_I.y(), 0.0).normalized();
      wheels.push_back(w);
    }
    filter_->step(imu, fixes, wheels);
  }
  const estimation::BaseState& x = filter_->state();
  out_.stamp = m.stamp;
  out_.position = x.r;
  out_.orientation = Eigen::Quaterniond(x.R);
  out_.linear_velocity = x.v;
  out_.angular_velocity = m.chassis_imu.angular_velocity - x.bg;
  out_.valid = true;
  return out_;
}

}  // namespace walkex::control
