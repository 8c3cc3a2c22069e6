#include "walkex/control/estimation/tsif_estimator.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "walkex/model/kinematics.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::control {
namespace {

/// Five fix periods without a fix is an outage, not a late fix: the ground slip is held.
constexpr double kSlipHeldAfterFixPeriods = 5.0;

/// The filter's noise model from sensors.yaml (the sensors' own figures and its estimator part).
estimation::FilterNoise filterNoise(const model::SensorConfig& s) {
  estimation::FilterNoise n;
  n.gyro = s.imus.chassis.gyro_noise;
  n.accelerometer = s.imus.chassis.accelerometer_noise;
  n.cabin_gyro = s.imus.cabin.gyro_noise;
  n.turn_rate = s.joints.encoder_velocity_noise;
  n.gyro_bias_walk = s.estimator.gyro_bias_walk;
  n.accel_bias_walk = s.estimator.accelerometer_bias_walk;
  n.gnss = s.gnss.noise_m;
  n.wheel_lateral = s.estimator.wheel_lateral_velocity_noise;
  n.wheel_normal = s.estimator.wheel_normal_velocity_noise;
  n.ground_slip = s.estimator.ground_slip_velocity_noise;
  n.ground_slip_time_s = s.estimator.ground_slip_time_s;
  n.ground_slip_fix_gap_s = kSlipHeldAfterFixPeriods / s.gnss.rate_hz;
  n.gnss_gate_chi2 = s.estimator.gnss_gate_chi2;
  n.wheel_gate_chi2 = s.estimator.wheel_gate_chi2;
  n.gnss_lockout_s = s.estimator.gnss_lockout_s;
  n.iterations = s.estimator.iterations;
  return n;
}

}  // namespace

TsifEstimator::TsifEstimator(const model::Model& model, const model::SensorConfig& sensors)
    : model_(model),
      sensors_(sensors),
      radius_(model.wheelRadius()),
      data_(model),
      q_(model.nominalConfiguration()),
      u_(Eigen::VectorXd::Zero(model.nu())) {
  for (const auto& a : sensors.gnss.antennas) antenna_frames_.push_back(model.frameId(a.frame));
  for (int l = 0; l < interface::kLegs; ++l)
    wheel_frames_[l] = model.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER");
  cabin_frame_ = model.frameId("CABIN");
  turn_joint_ = model.jointId("TURN");
  const model::Frame& cabin = model.frames()[cabin_frame_];
  if (cabin.body != model.joint(turn_joint_).body)
    throw std::invalid_argument("TsifEstimator: the CABIN frame is not on TURN's body");
  cabin_axis_C_ = cabin.R_body_frame.transpose() * model.body(cabin.body).axis;
  fixes_.reserve(sensors.gnss.antennas.size());
  wheels_.reserve(interface::kLegs);
  align_.q_low =
      Eigen::VectorXd::Constant(model.nJoints(), std::numeric_limits<double>::infinity());
  align_.q_high =
      Eigen::VectorXd::Constant(model.nJoints(), -std::numeric_limits<double>::infinity());
}

void TsifEstimator::kinematics(const interface::Measurement& m) {
  // The joints from the encoders, the base at the origin and at rest: frames come out in B.
  q_.head<7>() << 0, 0, 0, 0, 0, 0, 1;
  u_.setZero();
  for (const model::Joint& j : model_.joints()) {
    const int i = j.index;
    if (j.has_encoder && std::isfinite(m.joint_position[i])) q_[j.q_index] = m.joint_position[i];
    if (j.has_encoder && std::isfinite(m.joint_velocity[i])) u_[j.u_index] = m.joint_velocity[i];
  }
  model::forwardKinematics(model_, data_, q_, u_);
}

void TsifEstimator::align(const interface::Measurement& m, bool fresh_fix) {
  // Start-up alignment while standing: the means of the IMUs and of the antennas' fixes over the
  // alignment window give tilt (from gravity), gyro biases (the machine is still), position and
  // heading (from the antennas' baseline).
  if (!m.chassis_imu.valid) return;
  const double turn_rate = u_[model_.joint(turn_joint_).u_index];
  align_.f += m.chassis_imu.specific_force;
  align_.w += m.chassis_imu.angular_velocity;
  if (m.cabin_imu.valid && std::isfinite(turn_rate)) {
    align_.w_cabin += m.cabin_imu.angular_velocity - turn_rate * cabin_axis_C_;
    ++align_.cabin_samples;
  }
  ++align_.samples;
  align_.max_rate = std::max(align_.max_rate, m.chassis_imu.angular_velocity.norm());
  for (const model::Joint& j : model_.joints()) {
    const double x = m.joint_position[j.index];
    if (!j.has_encoder || !std::isfinite(x)) continue;
    align_.q_low[j.index] = std::min(align_.q_low[j.index], x);
    align_.q_high[j.index] = std::max(align_.q_high[j.index], x);
  }
  if (fresh_fix && fixes_.size() == 2) {
    for (int a = 0; a < 2; ++a) {
      align_.lever[a] += fixes_[a].lever_B;
      align_.measured[a] += fixes_[a].measured;
    }
    ++align_.fixes;
    last_gnss_ = m.gnss.stamp;
  }
  const int needed = std::max(
      1, static_cast<int>(std::lround(sensors_.estimator.alignment_s * sensors_.gnss.rate_hz)));
  if (align_.fixes < needed || align_.samples < 2) return;

  // Still? A standing machine's gyro reads its bias and noise only; a moving one's mean rate is
  // no bias estimate (and its accelerometer is off gravity by the motion). The gyro alone cannot
  // tell a bias from a slow turn, so the joints must have kept still too: none travelled further
  // over the window than that rate would (a controller that starts by steering its wheels to
  // their plan turned the base by 1.5 mrad in the first second, and a bias learned from that
  // drifted the heading by 9 mrad, 3.5 σ).
  const double still_rate =
      5.0 * std::hypot(sensors_.imus.chassis.gyro_noise, sensors_.imus.chassis.gyro_bias);
  const double travel = (align_.q_high - align_.q_low).cwiseMax(0.0).maxCoeff();
  const bool still = align_.max_rate < still_rate &&
                     travel < still_rate * std::max(sensors_.estimator.alignment_s, 0.1);
  const double n = align_.samples, nf = align_.fixes;
  const Eigen::Vector3d f_mean = align_.f / n;
  const Eigen::Vector3d up = f_mean.normalized();  // the up axis in B
  const double roll = std::atan2(up.y(), up.z()),
               pitch = std::atan2(-up.x(), std::hypot(up.y(), up.z()));
  const Eigen::Vector3d lever0 = align_.lever[0] / nf, lever1 = align_.lever[1] / nf;
  const Eigen::Vector3d z0 = align_.measured[0] / nf, z1 = align_.measured[1] / nf;
  const Eigen::Vector3d base_b = lever0 - lever1, meas = z0 - z1;
  const double yaw = std::atan2(meas.y(), meas.x()) - std::atan2(base_b.y(), base_b.x());
  estimation::BaseState x0;
  x0.R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
             .toRotationMatrix();
  x0.r = 0.5 * (z0 - x0.R * lever0 + z1 - x0.R * lever1);
  if (still) {
    x0.bg = align_.w / n;
    if (align_.cabin_samples > 0) x0.bc = align_.w_cabin / align_.cabin_samples;
  }

  // Its covariance. The tilt is as wrong as the accelerometer's bias makes it: f = g (−φ_y, φ_x, 1)
  // + b, so δφ_y = δb_x / g and δφ_x = −δb_y / g — fully correlated, which is what keeps the
  // (unobservable while driving straight) tilt–bias direction honest.
  const double g = f_mean.norm(), sb = std::max(1e-4, sensors_.imus.chassis.accelerometer_bias);
  const double sa_mean = sensors_.imus.chassis.accelerometer_noise / std::sqrt(n);
  const double s_pos = sensors_.gnss.noise_m / std::sqrt(2.0 * nf);
  const double s_heading =
      std::sqrt(2.0) * sensors_.gnss.noise_m / std::sqrt(nf) / std::max(0.1, base_b.norm());
  // Biases: learned while still (a still machine still sways a little), else as sensors.yaml draws
  // them.
  const double s_bg = still ? std::hypot(sensors_.imus.chassis.gyro_noise / std::sqrt(n), 1e-4)
                            : std::max(1e-5, sensors_.imus.chassis.gyro_bias);
  const double s_bc =
      still
          ? std::hypot(
                sensors_.imus.cabin.gyro_noise / std::sqrt(std::max(1, align_.cabin_samples)), 1e-4)
          : std::max(1e-5, sensors_.imus.cabin.gyro_bias);
  // Moving, the mean specific force is off gravity by the mean acceleration too (≲ 0.1 m/s² for
  // a machine that moves its base on its legs).
  const double s_motion = still ? 0.0 : 0.1;
  estimation::TwoStateFilter::Covariance P = estimation::TwoStateFilter::Covariance::Zero();
  // Moving, the heading's share of the position stays a plain spread (the tie below is for still).
  const double s_pos_heading = still ? 0.0 : 0.5 * base_b.norm() * s_heading;
  P.block<3, 3>(0, 0).diagonal().setConstant(s_pos * s_pos + s_pos_heading * s_pos_heading);
  P(3, 3) = P(4, 4) = (sb * sb + sa_mean * sa_mean + s_motion * s_motion) / (g * g);
  P(5, 5) = s_heading * s_heading;
  P.block<3, 3>(6, 6).diagonal().setConstant(std::pow(still ? 0.01 : 0.1, 2));
  P.block<3, 3>(9, 9).diagonal().setConstant(s_bg * s_bg);
  P.block<3, 3>(12, 12).diagonal().setConstant(sb * sb);
  P(4, 12) = P(12, 4) = sb * sb / g;   // δφ_y with δb_x
  P(3, 13) = P(13, 3) = -sb * sb / g;  // δφ_x with δb_y
  P.block<3, 3>(15, 15).diagonal().setConstant(s_bc * s_bc);
  // The slip: anything its own process allows (a machine that starts on a slope may be sliding).
  const double s_slip = sensors_.estimator.ground_slip_velocity_noise;
  P.block<2, 2>(18, 18).diagonal().setConstant(s_slip * s_slip);
  // The position came from the fixes through the estimated attitude: r̂ = z̄ − R̂ l̄, so with
  // R = R̂ Exp(δφ) its error is δr = (z̄'s noise) + R̂ [l̄]× δφ. The antennas sit metres from the
  // base, so a tilt of 2 mrad alone moves it by millimetres — as much as the fixes' noise — and
  // ties it to the tilt and hence to the accelerometer bias. Only for a still machine: one that
  // moved had another attitude and lever at every fix, and the window's means are off by that
  // motion, not by this map (tied, posture_sine's pitch error grew from 0.48° to 0.86° at most).
  if (still) {
    estimation::TwoStateFilter::Covariance T = estimation::TwoStateFilter::Covariance::Identity();
    T.block<3, 3>(0, 3) = x0.R * model::skew(0.5 * (lever0 + lever1));
    P = T * P * T.transpose();
  }
  filter_ = std::make_unique<estimation::TwoStateFilter>(x0, P, filterNoise(sensors_));
  aligned_still_ = still;
  last_stamp_ = m.stamp;
}

const interface::EstimatedState& TsifEstimator::update(
    const interface::Measurement& m, const std::array<bool, interface::kLegs>& stance, double now) {
  kinematics(m);
  std::vector<estimation::GnssPosition>& fixes = fixes_;
  fixes.clear();
  bool fresh_fix = m.gnss.valid && m.gnss.stamp > last_gnss_;
  for (int a = 0; a < m.gnss.antennas; ++a) fresh_fix = fresh_fix && m.gnss.position[a].allFinite();
  if (fresh_fix) {
    for (int a = 0; a < m.gnss.antennas && a < static_cast<int>(antenna_frames_.size()); ++a) {
      estimation::GnssPosition g;
      const int f = antenna_frames_[a];
      g.lever_B = data_.p_frame[f] + data_.R_frame[f] * sensors_.gnss.antennas[a].position;
      g.measured = m.gnss.position[a];
      fixes.push_back(g);
    }
  }
  if (!filter_) {
    align(m, fresh_fix);
    if (!filter_) return out_;
  } else {
    const double dt = std::clamp(m.stamp - last_stamp_, 1e-4, 0.1);
    last_stamp_ = m.stamp;
    estimation::ImuPropagation imu;
    imu.dt = dt;
    imu.gyro = m.chassis_imu.angular_velocity;
    imu.specific_force = m.chassis_imu.specific_force;
    // A fix is as old as the GNSS stamp says, and may be newer than the IMU and encoder sample
    // (RTK comes over its own link): moved to the sample's time by the base velocity.
    if (fresh_fix) {
      const Eigen::Vector3d shift = filter_->state().v * (m.stamp - m.gnss.stamp);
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
      const model::Vector6d tw =
          model::frameVelocity(model_, data_, f, model::ReferenceFrame::kWorldAligned);  // in B
      estimation::WheelKinematics w;
      w.point_B = data_.p_frame[f] + d;
      w.velocity_rel_B = tw.head<3>() + tw.tail<3>().cross(d);
      w.gyro = m.chassis_imu.angular_velocity;
      const Eigen::Vector3d axle_I = x.R * data_.R_frame[f].col(1);
      w.lateral_I = Eigen::Vector3d(axle_I.x(), axle_I.y(), 0.0).normalized();
      wheels.push_back(w);
    }
    // The cabin gyro through TURN (the cabin frame and the TURN rate from the encoders).
    estimation::CabinGyro cabin;
    const bool use_cabin = m.cabin_imu.valid && m.chassis_imu.valid &&
                           std::isfinite(u_[model_.joint(turn_joint_).u_index]);
    if (use_cabin) {
      cabin.R_BC = data_.R_frame[cabin_frame_];
      cabin.axis_C = cabin_axis_C_;
      cabin.turn_rate = u_[model_.joint(turn_joint_).u_index];
      cabin.chassis_gyro = m.chassis_imu.angular_velocity;
      cabin.cabin_gyro = m.cabin_imu.angular_velocity;
    }
    if (use_cabin) {
      imu.with_cabin = true;
      imu.cabin.R_BC = cabin.R_BC;
      imu.cabin.gyro = cabin.cabin_gyro;
      imu.cabin.slew_B = cabin.turn_rate * (cabin.R_BC * cabin.axis_C);
    }
    report_ = filter_->step(imu, fixes, wheels, use_cabin ? &cabin : nullptr);
    if (report_.gnss_used > 0) last_gnss_used_ = m.stamp;
  }
  const estimation::BaseState& x = filter_->state();
  const Eigen::Matrix<double, estimation::kErrorDim, estimation::kErrorDim> P =
      filter_->covariance();
  out_.stamp = m.stamp;
  out_.position = x.r;
  out_.orientation = Eigen::Quaterniond(x.R);
  out_.linear_velocity = x.v;
  out_.ground_slip = x.slip;
  // The angular rate: both gyros, each bias-corrected, weighted by their noise per axis of B
  // (the cabin one carries the TURN rate's noise along TURN's axis).
  const estimation::FilterNoise& n = filter_->noise();
  const Eigen::Vector3d w_chassis = m.chassis_imu.angular_velocity - x.bg;
  const Eigen::Matrix3d S_chassis =
      (n.gyro * n.gyro) * Eigen::Matrix3d::Identity() + P.block<3, 3>(9, 9);
  if (m.cabin_imu.valid && std::isfinite(u_[model_.joint(turn_joint_).u_index])) {
    const Eigen::Matrix3d R_BC = data_.R_frame[cabin_frame_];
    const Eigen::Vector3d a_B = R_BC * cabin_axis_C_;
    const double turn_rate = u_[model_.joint(turn_joint_).u_index];
    const Eigen::Vector3d w_cabin = R_BC * (m.cabin_imu.angular_velocity - x.bc) - turn_rate * a_B;
    const Eigen::Matrix3d S_cabin = (n.cabin_gyro * n.cabin_gyro) * Eigen::Matrix3d::Identity() +
                                    R_BC * P.block<3, 3>(15, 15) * R_BC.transpose() +
                                    n.turn_rate * n.turn_rate * a_B * a_B.transpose();
    const Eigen::Matrix3d I_c = S_chassis.inverse(), I_k = S_cabin.inverse();
    const Eigen::Matrix3d S = (I_c + I_k).inverse();
    out_.angular_velocity = S * (I_c * w_chassis + I_k * w_cabin);
    out_.covariance.bottomRightCorner<3, 3>() = S;
  } else {
    out_.angular_velocity = w_chassis;
    out_.covariance.bottomRightCorner<3, 3>() = S_chassis;
  }
  out_.covariance.topLeftCorner<9, 9>() = P.topLeftCorner<9, 9>();
  out_.covariance.topRightCorner<9, 3>().setZero();
  out_.covariance.bottomLeftCorner<3, 9>().setZero();
  // The base's acceleration in I from this sample, and how well one sample predicts the next: the
  // spread of that one-step error (over kAccelSpreadWindow) is what the latency move below cannot
  // know. Without it the moved state was overconfident in every jolt (a wheel onto the bump):
  // NEES above its 95 % bound in 5 % of estimator_arc_60s's samples instead of 2.5 %.
  const Eigen::Vector3d a_I = x.R * (m.chassis_imu.specific_force - x.ba) + kGravity;
  if (accel_stamp_ >= 0.0) {
    const double dt = std::clamp(m.stamp - accel_stamp_, 1e-4, 0.1);
    const Eigen::Vector3d e = a_I - accel_last_;
    accel_spread_ +=
        (1.0 - std::exp(-dt / kAccelSpreadWindow)) * (e * e.transpose() - accel_spread_);
  }
  accel_last_ = a_I;
  accel_stamp_ = m.stamp;
  // Moved to `now` over the sensors' latency at constant acceleration and rate, the covariance
  // with it: the position takes the velocity's, the velocity the acceleration's unknown change.
  if (std::isfinite(now) && now > m.stamp) {
    const double lag = std::min(now - m.stamp, 0.1);
    out_.stamp = m.stamp + lag;
    out_.position += x.v * lag + 0.5 * lag * lag * a_I;
    out_.linear_velocity += lag * a_I;
    out_.orientation =
        (out_.orientation * model::quatExp(out_.angular_velocity * lag)).normalized();
    Eigen::Matrix<double, 12, 12>& C = out_.covariance;
    const Eigen::Matrix3d P_vv = C.block<3, 3>(6, 6), P_rv = C.block<3, 3>(0, 6);
    const Eigen::Matrix3d Q = lag * lag * accel_spread_;
    C.block<3, 3>(0, 0) +=
        lag * (P_rv + P_rv.transpose()) + lag * lag * P_vv + 0.25 * lag * lag * Q;
    C.block<3, 3>(0, 6) += lag * P_vv + 0.5 * lag * Q;
    C.block<3, 3>(6, 0) = C.block<3, 3>(0, 6).transpose();
    C.block<3, 3>(6, 6) += Q;
    C.block<3, 3>(3, 3) += lag * lag * C.block<3, 3>(9, 9);  // the attitude takes the rate's
  }
  out_.valid = true;
  return out_;
}

}  // namespace walkex::control
