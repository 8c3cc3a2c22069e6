#include "walkex/control/estimation/two_state_filter.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "walkex/model/so3.hpp"

namespace walkex::control::estimation {

constexpr int kN = kErrorDim;
using MatN = Eigen::Matrix<double, kN, kN>;
using Mat2N = Eigen::Matrix<double, 2 * kN, 2 * kN>;
using Vec2N = Eigen::Matrix<double, 2 * kN, 1>;
using VecN = Eigen::Matrix<double, kN, 1>;

namespace {

/// The current state's information with the previous one marginalised out.
MatN marginal(const Mat2N& H) {
  return H.bottomRightCorner<kN, kN>() -
         H.bottomLeftCorner<kN, kN>() *
             H.topLeftCorner<kN, kN>().llt().solve(H.topRightCorner<kN, kN>());
}

}  // namespace

TwoStateFilter::TwoStateFilter(const BaseState& initial, const Covariance& P0, FilterNoise noise)
    : x_(initial), info_(P0.llt().solve(MatN::Identity())), n_(noise) {}

TwoStateFilter::Covariance TwoStateFilter::covariance() const {
  return info_.llt().solve(MatN::Identity());
}

StepReport TwoStateFilter::step(const ImuPropagation& imu_in, const std::vector<GnssPosition>& gnss,
                                const std::vector<WheelKinematics>& wheels,
                                const CabinGyro* cabin) {
  const double dt = imu_in.dt;
  since_fix_s_ = gnss.empty() ? since_fix_s_ + dt : 0.0;
  const bool slip_held = since_fix_s_ > n_.ground_slip_fix_gap_s;
  ImuPropagation imu = imu_in;
  imu.slip_decay = slip_held ? 1.0 : std::exp(-dt / n_.ground_slip_time_s);
  // The IMU residual's weights (1/σ per row).
  VecN w_imu;
  const double sa = n_.accelerometer, sg = n_.gyro;
  w_imu.segment<3>(0).setConstant(1.0 / std::max(1e-12, 0.5 * sa * dt * dt));
  // The mean of two gyros is √2 less noisy (the TURN rate's noise left to the difference).
  const double s_rate =
      imu.with_cabin ? 0.5 * std::sqrt(sg * sg + n_.cabin_gyro * n_.cabin_gyro) : sg;
  w_imu.segment<3>(3).setConstant(1.0 / std::max(1e-12, s_rate * dt));
  w_imu.segment<3>(6).setConstant(1.0 / std::max(1e-12, sa * dt));
  w_imu.segment<3>(9).setConstant(1.0 / std::max(1e-12, n_.gyro_bias_walk * std::sqrt(dt)));
  w_imu.segment<3>(12).setConstant(1.0 / std::max(1e-12, n_.accel_bias_walk * std::sqrt(dt)));
  w_imu.segment<3>(15).setConstant(1.0 / std::max(1e-12, n_.gyro_bias_walk * std::sqrt(dt)));
  // Gauss–Markov: s1 = a s0 + w keeps the slip's spread at σ when w's is σ √(1 − a²).
  // Held: a micrometre per second per step, as firmly as the IMU holds the position.
  constexpr double kHeldSlipStep = 1e-6;
  w_imu.segment<2>(18).setConstant(
      slip_held ? 1.0 / kHeldSlipStep
                : 1.0 / std::max(1e-12, n_.ground_slip *
                                            std::sqrt(1.0 - imu.slip_decay * imu.slip_decay)));
  const double w_lat = 1.0 / (n_.wheel_lateral * n_.wheel_lateral),
               w_nor = 1.0 / (n_.wheel_normal * n_.wheel_normal);
  const double w_gnss = 1.0 / (n_.gnss * n_.gnss);
  // The cabin gyro residual's information: both gyros' noise, the TURN rate's along its axis.
  Eigen::Matrix3d W_cabin = Eigen::Matrix3d::Zero();
  if (cabin)
    W_cabin = ((n_.cabin_gyro * n_.cabin_gyro + sg * sg) * Eigen::Matrix3d::Identity() +
               n_.turn_rate * n_.turn_rate * cabin->axis_C * cabin->axis_C.transpose())
                  .inverse();

  const BaseState prior = x_;
  BaseState x0 = x_;
  // The current state's first guess: the IMU's own prediction.
  BaseState x1 = x_;
  const Eigen::Vector3d a = x_.R * (imu.specific_force - x_.ba) + imu.gravity;
  x1.r = x_.r + x_.v * dt + 0.5 * a * dt * dt;
  x1.v = x_.v + a * dt;
  x1.R = x_.R * model::quatExp(imu.rate(x_) * dt).toRotationMatrix();

  Mat2N H;
  Vec2N g;
  ImuPropagation::Residual e;
  ImuPropagation::Jacobian J0, J1;
  Eigen::Matrix<double, kN, 2 * kN> J;
  const auto addImuAndPrior = [&]() {
    H.setZero();
    g.setZero();
    // Prior on x0: e_p = x0 ⊟ prior; its Jacobian is ≈ I near the prior.
    VecN ep;
    ep.segment<3>(0) = x0.r - prior.r;
    ep.segment<3>(3) = model::rotationLog(prior.R.transpose() * x0.R);
    ep.segment<3>(6) = x0.v - prior.v;
    ep.segment<3>(9) = x0.bg - prior.bg;
    ep.segment<3>(12) = x0.ba - prior.ba;
    ep.segment<3>(15) = x0.bc - prior.bc;
    ep.segment<2>(18) = x0.slip - prior.slip;
    H.topLeftCorner<kN, kN>() += info_;
    g.head<kN>() += info_ * ep;
    imu.evaluate(x0, x1, e, J0, J1);
    J << w_imu.asDiagonal() * J0, w_imu.asDiagonal() * J1;
    H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
    g += J.transpose() * (w_imu.asDiagonal() * e);
    H.triangularView<Eigen::StrictlyUpper>() = H.transpose();
  };

  // Locked out (the last step's fixes failed the gate, and none has passed it for
  // gnss_lockout_s): scaling the position and velocity rows and columns of the information by √α
  // keeps it positive semi-definite and makes their covariance 1/α times larger. The slip keeps
  // its own: released with the velocity, the wheels' rows could no longer tell the two apart and
  // the next step's solve was near singular (an estimate 30 m off for a tick, joint-pd in mud).
  if (locked_out_) {
    constexpr double kRelease = 1e-3;  // √α, α = 1e-6
    for (int i : {0, 1, 2, 6, 7, 8}) {
      info_.row(i) *= kRelease;
      info_.col(i) *= kRelease;
    }
    locked_out_ = rejecting_ = false;
    ++releases_;
  }

  // Gating against the predicted covariance.
  StepReport report;
  use_gnss_.assign(gnss.size(), 1);
  use_wheel_.assign(2 * wheels.size(), 1);
  {
    addImuAndPrior();
    const MatN P = marginal(H).llt().solve(MatN::Identity());
    for (size_t k = 0; k < gnss.size(); ++k) {
      Eigen::Vector3d eg;
      Eigen::Matrix<double, 3, kN> Jg;
      gnss[k].evaluate(x1, eg, Jg);
      const Eigen::Matrix3d S =
          Jg * P * Jg.transpose() + n_.gnss * n_.gnss * Eigen::Matrix3d::Identity();
      if (eg.dot(S.llt().solve(eg)) > n_.gnss_gate_chi2) use_gnss_[k] = 0;
    }
    for (size_t k = 0; k < wheels.size(); ++k) {
      Eigen::Vector2d ew;
      Eigen::Matrix<double, 2, kN> Jw;
      wheels[k].evaluate(x1, ew, Jw, !slip_held);  // held: on the ground's own slip of 0
      for (int row = 0; row < 2; ++row) {
        const double s2 =
            Jw.row(row).dot(P * Jw.row(row).transpose()) + (row == 0 ? 1.0 / w_lat : 1.0 / w_nor);
        if (ew[row] * ew[row] / s2 > n_.wheel_gate_chi2) use_wheel_[2 * k + row] = 0;
      }
    }
  }
  for (char u : use_gnss_) (u ? report.gnss_used : report.gnss_rejected)++;
  for (char u : use_wheel_) (u ? report.wheel_rows_used : report.wheel_rows_rejected)++;
  rejected_gnss_ += report.gnss_rejected;
  rejected_wheel_rows_ += report.wheel_rows_rejected;
  // An outage alone is no lock-out: the time only counts once the next fixes fail too.
  if (!gnss.empty() && report.gnss_used > 0) rejecting_ = false;
  if (!gnss.empty() && report.gnss_used == 0) {
    if (!rejecting_) rejecting_ = true, rejected_since_s_ = 0.0;
    locked_out_ = rejected_since_s_ > n_.gnss_lockout_s;
  }
  rejected_since_s_ += dt;

  for (int it = 0; it < n_.iterations; ++it) {
    if (it > 0) addImuAndPrior();
    for (size_t k = 0; k < gnss.size(); ++k) {
      if (!use_gnss_[k]) continue;
      Eigen::Vector3d eg;
      Eigen::Matrix<double, 3, kN> Jg;
      gnss[k].evaluate(x1, eg, Jg);
      H.bottomRightCorner<kN, kN>() += w_gnss * Jg.transpose() * Jg;
      g.tail<kN>() += w_gnss * Jg.transpose() * eg;
    }
    for (size_t k = 0; k < wheels.size(); ++k) {
      Eigen::Vector2d ew;
      Eigen::Matrix<double, 2, kN> Jw;
      wheels[k].evaluate(x1, ew, Jw, !slip_held);  // held: on the ground's own slip of 0
      for (int row = 0; row < 2; ++row) {
        if (!use_wheel_[2 * k + row]) continue;
        const double w = row == 0 ? w_lat : w_nor;
        H.bottomRightCorner<kN, kN>() += w * Jw.row(row).transpose() * Jw.row(row);
        g.tail<kN>() += w * Jw.row(row).transpose() * ew[row];
      }
    }
    if (cabin) {
      Eigen::Vector3d ec;
      Eigen::Matrix<double, 3, kN> Jc;
      cabin->evaluate(x1, ec, Jc);
      H.bottomRightCorner<kN, kN>() += Jc.transpose() * W_cabin * Jc;
      g.tail<kN>() += Jc.transpose() * (W_cabin * ec);
    }
    const Vec2N d = -H.llt().solve(g);
    x0 = boxPlus(x0, d.head<kN>());
    x1 = boxPlus(x1, d.tail<kN>());
  }
  info_ = marginal(H);
  x_ = x1;
  return report;
}

}  // namespace walkex::control::estimation
