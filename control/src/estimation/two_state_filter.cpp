#include "walkex/control/estimation/two_state_filter.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "walkex/model/so3.hpp"

namespace walkex::control::estimation {

using Mat15 = Eigen::Matrix<double, kErrorDim, kErrorDim>;
using Mat30 = Eigen::Matrix<double, 2 * kErrorDim, 2 * kErrorDim>;
using Vec30 = Eigen::Matrix<double, 2 * kErrorDim, 1>;
using Vec15 = Eigen::Matrix<double, kErrorDim, 1>;

TwoStateFilter::TwoStateFilter(const BaseState& initial, const Mat15& P0, FilterNoise noise)
    : x_(initial), info_(P0.llt().solve(Mat15::Identity())), n_(noise) {}

Mat15 TwoStateFilter::covariance() const { return info_.llt().solve(Mat15::Identity()); }

int TwoStateFilter::step(const ImuPropagation& imu, const std::vector<GnssPosition>& gnss,
                         const std::vector<WheelKinematics>& wheels) {
  const double dt = imu.dt;
  // The IMU residual's weights (1/σ per row).
  Vec15 w_imu;
  const double sa = n_.accelerometer, sg = n_.gyro;
  w_imu.segment<3>(0).setConstant(1.0 / std::max(1e-12, 0.5 * sa * dt * dt));
  w_imu.segment<3>(3).setConstant(1.0 / std::max(1e-12, sg * dt));
  w_imu.segment<3>(6).setConstant(1.0 / std::max(1e-12, sa * dt));
  w_imu.segment<3>(9).setConstant(1.0 / std::max(1e-12, n_.gyro_bias_walk * std::sqrt(dt)));
  w_imu.segment<3>(12).setConstant(1.0 / std::max(1e-12, n_.accel_bias_walk * std::sqrt(dt)));

  const BaseState prior = x_;
  BaseState x0 = x_;
  // The current state's first guess: the IMU's own prediction.
  BaseState x1 = x_;
  const Eigen::Vector3d a = x_.R * (imu.specific_force - x_.ba) + imu.gravity;
  x1.r = x_.r + x_.v * dt + 0.5 * a * dt * dt;
  x1.v = x_.v + a * dt;
  x1.R = x_.R * model::quatExp((imu.gyro - x_.bg) * dt).toRotationMatrix();

  // Gating: the GNSS residuals against the predicted covariance (prior + IMU, marginalised).
  std::vector<bool>& use = use_;
  use.assign(gnss.size(), true);
  Mat30 H;
  Vec30 g;
  Eigen::Matrix<double, 15, 1> e;
  Eigen::Matrix<double, 15, kErrorDim> J0, J1;
  const auto addImuAndPrior = [&]() {
    H.setZero();
    g.setZero();
    // Prior on x0: e_p = x0 ⊟ prior; at x0 = prior it is 0 with Jacobian ≈ I.
    Vec15 ep = Vec15::Zero();
    ep.segment<3>(0) = x0.r - prior.r;
    ep.segment<3>(3) = model::rotationLog(prior.R.transpose() * x0.R);
    ep.segment<3>(6) = x0.v - prior.v;
    ep.segment<3>(9) = x0.bg - prior.bg;
    ep.segment<3>(12) = x0.ba - prior.ba;
    H.topLeftCorner<15, 15>() += info_;
    g.head<15>() += info_ * ep;
    imu.evaluate(x0, x1, e, J0, J1);
    const Eigen::Matrix<double, 15, 30> J = (Eigen::Matrix<double, 15, 30>() << J0, J1).finished();
    const Eigen::Matrix<double, 15, 30> WJ = w_imu.asDiagonal() * J;
    H += WJ.transpose() * WJ;
    g += WJ.transpose() * (w_imu.asDiagonal() * e);
  };
  {
    addImuAndPrior();
    const Mat15 Hpred = H.bottomRightCorner<15, 15>() -
                        H.bottomLeftCorner<15, 15>() * H.topLeftCorner<15, 15>().llt().solve(H.topRightCorner<15, 15>());
    const Mat15 P = Hpred.llt().solve(Mat15::Identity());
    for (size_t k = 0; k < gnss.size(); ++k) {
      Eigen::Vector3d eg;
      Eigen::Matrix<double, 3, kErrorDim> Jg;
      gnss[k].evaluate(x1, eg, Jg);
      const Eigen::Matrix3d S = Jg * P * Jg.transpose() + n_.gnss * n_.gnss * Eigen::Matrix3d::Identity();
      const double d2 = eg.dot(S.llt().solve(eg));
      if (d2 > n_.gnss_gate_chi2) {
        use[k] = false;
        ++rejected_;
      }
    }
  }
  int used = 0;
  for (size_t k = 0; k < gnss.size(); ++k) used += use[k];

  for (int it = 0; it < n_.iterations; ++it) {
    addImuAndPrior();
    for (size_t k = 0; k < gnss.size(); ++k) {
      if (!use[k]) continue;
      Eigen::Vector3d eg;
      Eigen::Matrix<double, 3, kErrorDim> Jg;
      gnss[k].evaluate(x1, eg, Jg);
      const double w2 = 1.0 / (n_.gnss * n_.gnss);
      H.bottomRightCorner<15, 15>() += w2 * Jg.transpose() * Jg;
      g.tail<15>() += w2 * Jg.transpose() * eg;
    }
    for (const WheelKinematics& wk : wheels) {
      Eigen::Vector2d ew;
      Eigen::Matrix<double, 2, kErrorDim> Jw;
      wk.evaluate(x1, ew, Jw);
      const double w2 = 1.0 / (n_.wheel_velocity * n_.wheel_velocity);
      H.bottomRightCorner<15, 15>() += w2 * Jw.transpose() * Jw;
      g.tail<15>() += w2 * Jw.transpose() * ew;
    }
    const Vec30 d = -H.llt().solve(g);
    x0 = boxPlus(x0, d.head<15>());
    x1 = boxPlus(x1, d.tail<15>());
  }
  // Marginalise the previous state: the current state's information.
  info_ = H.bottomRightCorner<15, 15>() -
          H.bottomLeftCorner<15, 15>() * H.topLeftCorner<15, 15>().llt().solve(H.topRightCorner<15, 15>());
  x_ = x1;
  return used;
}

}  // namespace walkex::control::estimation
