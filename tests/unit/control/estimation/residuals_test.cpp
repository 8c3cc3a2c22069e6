// Every residual's Jacobians against central finite differences on the state manifold, at random
// states, and each residual zero where its model holds exactly.
#include <random>

#include <gtest/gtest.h>

#include "walkex/control/estimation/residuals.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::control::estimation {
namespace {

using VecN = Eigen::Matrix<double, kErrorDim, 1>;

BaseState randomState(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const auto v3 = [&](double s) { return Eigen::Vector3d(s * n(rng), s * n(rng), s * n(rng)); };
  BaseState x;
  x.r = v3(10.0);
  x.R = model::quatExp(v3(1.0)).toRotationMatrix();
  x.v = v3(1.0);
  x.bg = v3(0.01);
  x.ba = v3(0.1);
  x.bc = v3(0.01);
  x.slip = v3(0.2).head<2>();
  return x;
}

/// Central differences of f along each error-state direction of x.
template <int Rows, class F>
Eigen::Matrix<double, Rows, kErrorDim> numeric(const BaseState& x, F f) {
  Eigen::Matrix<double, Rows, kErrorDim> J;
  const double h = 1e-6;
  for (int k = 0; k < kErrorDim; ++k) {
    VecN d = VecN::Zero();
    d[k] = h;
    J.col(k) = (f(boxPlus(x, d)) - f(boxPlus(x, -d))) / (2 * h);
  }
  return J;
}

TEST(Residuals, ImuPropagationJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 40; ++trial) {
    const BaseState x0 = randomState(rng), x1 = randomState(rng);
    ImuPropagation imu;
    imu.gyro = Eigen::Vector3d(0.1, -0.3, 0.2);
    imu.specific_force = Eigen::Vector3d(0.5, -0.2, 9.7);
    imu.dt = 0.05;
    imu.slip_decay = 0.97;
    imu.with_cabin = trial % 2 == 1;  // the rate: the mean of the chassis and the cabin gyro
    imu.cabin.R_BC = Eigen::AngleAxisd(0.4 * trial, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    imu.cabin.gyro = Eigen::Vector3d(-0.05, 0.2, 0.3);
    imu.cabin.slew_B = Eigen::Vector3d(0.0, 0.0, 0.1);
    ImuPropagation::Residual e;
    ImuPropagation::Jacobian J0, J1;
    imu.evaluate(x0, x1, e, J0, J1);
    const auto r0 = [&](const BaseState& x) {
      ImuPropagation::Residual out;
      ImuPropagation::Jacobian a, b;
      imu.evaluate(x, x1, out, a, b);
      return out;
    };
    const auto r1 = [&](const BaseState& x) {
      ImuPropagation::Residual out;
      ImuPropagation::Jacobian a, b;
      imu.evaluate(x0, x, out, a, b);
      return out;
    };
    EXPECT_LT((J0 - numeric<kErrorDim>(x0, r0)).norm(), 1e-6 * (1 + J0.norm())) << trial;
    EXPECT_LT((J1 - numeric<kErrorDim>(x1, r1)).norm(), 1e-6 * (1 + J1.norm())) << trial;
  }
}

TEST(Residuals, ImuPropagationIsZeroAlongItsOwnPrediction) {
  std::mt19937 rng(2);
  const BaseState x0 = randomState(rng);
  ImuPropagation imu;
  imu.gyro = Eigen::Vector3d(0.2, 0.1, -0.4);
  imu.specific_force = Eigen::Vector3d(1.0, 0.0, 9.81);
  imu.dt = 0.01;
  BaseState x1 = x0;
  const Eigen::Vector3d a = x0.R * (imu.specific_force - x0.ba) + imu.gravity;
  x1.r = x0.r + x0.v * imu.dt + 0.5 * a * imu.dt * imu.dt;
  x1.v = x0.v + a * imu.dt;
  x1.R = x0.R * model::quatExp((imu.gyro - x0.bg) * imu.dt).toRotationMatrix();
  ImuPropagation::Residual e;
  ImuPropagation::Jacobian J0, J1;
  imu.evaluate(x0, x1, e, J0, J1);
  EXPECT_LT(e.norm(), 1e-12);
}

TEST(Residuals, GnssAndWheelKinematicsJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const BaseState x = randomState(rng);
    GnssPosition g;
    g.lever_B = Eigen::Vector3d(-1.8, 0.9, 1.9);
    g.measured = x.r + Eigen::Vector3d(0.3, -0.2, 0.1);
    Eigen::Vector3d e3;
    Eigen::Matrix<double, 3, kErrorDim> Jg;
    g.evaluate(x, e3, Jg);
    const auto fg = [&](const BaseState& s) {
      Eigen::Vector3d out;
      Eigen::Matrix<double, 3, kErrorDim> unused;
      g.evaluate(s, out, unused);
      return out;
    };
    EXPECT_LT((Jg - numeric<3>(x, fg)).norm(), 1e-6 * (1 + Jg.norm())) << trial;

    WheelKinematics w;
    w.point_B = Eigen::Vector3d(2.48, 1.62, -0.94);
    w.velocity_rel_B = Eigen::Vector3d(0.05, -0.02, 0.01);
    w.gyro = Eigen::Vector3d(0.02, -0.01, 0.3);
    w.lateral_I = Eigen::Vector3d(0.1, 0.99, 0.0).normalized();
    Eigen::Vector2d e2;
    Eigen::Matrix<double, 2, kErrorDim> Jw;
    w.evaluate(x, e2, Jw);
    const auto fw = [&](const BaseState& s) {
      Eigen::Vector2d out;
      Eigen::Matrix<double, 2, kErrorDim> unused;
      w.evaluate(s, out, unused);
      return out;
    };
    EXPECT_LT((Jw - numeric<2>(x, fw)).norm(), 1e-6 * (1 + Jw.norm())) << trial;
    // With the slip held (a GNSS outage), the row is on a slip of 0 and does not move it.
    const auto fw_held = [&](const BaseState& s) {
      Eigen::Vector2d out;
      Eigen::Matrix<double, 2, kErrorDim> unused;
      w.evaluate(s, out, unused, false);
      return out;
    };
    Eigen::Matrix<double, 2, kErrorDim> Jw_held;
    Eigen::Vector2d e_held;
    w.evaluate(x, e_held, Jw_held, false);
    EXPECT_LT((Jw_held - numeric<2>(x, fw_held)).norm(), 1e-6 * (1 + Jw_held.norm())) << trial;
    EXPECT_NEAR(e_held[0] - e2[0], w.lateral_I.head<2>().dot(x.slip), 1e-12) << trial;
    EXPECT_TRUE((Jw_held.block<2, 2>(0, 18).isZero())) << trial;

    CabinGyro c;
    c.R_BC = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    c.turn_rate = 0.2;
    c.chassis_gyro = Eigen::Vector3d(0.02, -0.01, 0.3);
    c.cabin_gyro = Eigen::Vector3d(-0.01, 0.03, 0.45);
    Eigen::Matrix<double, 3, kErrorDim> Jc;
    c.evaluate(x, e3, Jc);
    const auto fc = [&](const BaseState& s) {
      Eigen::Vector3d out;
      Eigen::Matrix<double, 3, kErrorDim> unused;
      c.evaluate(s, out, unused);
      return out;
    };
    EXPECT_LT((Jc - numeric<3>(x, fc)).norm(), 1e-6 * (1 + Jc.norm())) << trial;
  }
}

TEST(Residuals, CabinGyroIsZeroForTheRateTheTwinWouldMeasure) {
  std::mt19937 rng(4);
  const BaseState x = randomState(rng);
  const Eigen::Vector3d w_B(0.05, -0.02, 0.1);
  CabinGyro c;
  c.R_BC = Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.turn_rate = 0.3;
  c.chassis_gyro = w_B + x.bg;
  c.cabin_gyro = c.R_BC.transpose() * w_B + c.turn_rate * Eigen::Vector3d::UnitZ() + x.bc;
  Eigen::Vector3d e;
  Eigen::Matrix<double, 3, kErrorDim> J;
  c.evaluate(x, e, J);
  EXPECT_LT(e.norm(), 1e-12);
}

}  // namespace
}  // namespace walkex::control::estimation
