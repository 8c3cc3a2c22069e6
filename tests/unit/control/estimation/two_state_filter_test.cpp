// The two-state filter on synthetic data with a known truth: a standing machine, noisy IMU with
// biases, two GNSS antennas at 10 Hz, four stance wheels. It converges from a wrong start, keeps
// its covariance consistent, rejects a 2 m GNSS outlier, and is released to the GNSS when it
// has drifted beyond its own covariance.
#include <limits>
#include <random>
#include <utility>

#include <gtest/gtest.h>

#include "walkex/control/estimation/two_state_filter.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::control::estimation {
namespace {

struct Synthetic {
  BaseState truth;
  std::mt19937 rng{5};
  std::normal_distribution<double> n{0.0, 1.0};
  FilterNoise noise;
  const std::vector<Eigen::Vector3d> levers = {{-1.8, 0.9, 1.9}, {-1.8, -0.9, 1.9}};
  const std::vector<Eigen::Vector3d> wheels = {
      {2.48, 1.62, -0.94}, {2.48, -1.62, -0.94}, {-2.28, 1.26, -0.95}, {-2.28, -1.26, -0.95}};

  Synthetic() {
    truth.r = Eigen::Vector3d(1.0, 2.0, 0.9);
    truth.R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
               Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()) *
               Eigen::AngleAxisd(-0.01, Eigen::Vector3d::UnitY()))
                  .toRotationMatrix();
    truth.bg = Eigen::Vector3d(1e-3, -5e-4, 2e-4);
    truth.ba = Eigen::Vector3d(0.02, -0.01, 0.015);
  }
  Eigen::Vector3d noise3(double s) { return Eigen::Vector3d(s * n(rng), s * n(rng), s * n(rng)); }
  ImuPropagation imu(double dt) {
    ImuPropagation p;
    p.dt = dt;
    p.gyro = truth.bg + noise3(noise.gyro);
    p.specific_force = truth.R.transpose() * (-p.gravity) + truth.ba + noise3(noise.accelerometer);
    return p;
  }
  std::vector<GnssPosition> gnss(double outlier = 0.0) {
    std::vector<GnssPosition> g;
    for (const auto& l : levers) {
      GnssPosition p;
      p.lever_B = l;
      p.measured = truth.r + truth.R * l + noise3(noise.gnss);
      g.push_back(p);
    }
    g[0].measured.x() += outlier;
    return g;
  }
  std::vector<WheelKinematics> stance(const Eigen::Vector3d& gyro) {
    std::vector<WheelKinematics> w;
    for (const auto& p : wheels) {
      WheelKinematics k;
      k.point_B = p;
      k.gyro = gyro;
      k.lateral_I = truth.R.col(1);
      w.push_back(k);
    }
    return w;
  }
};

BaseState wrongStart(const BaseState& truth) {
  BaseState x = truth;
  x.r += Eigen::Vector3d(0.1, -0.08, 0.05);
  x.R = Eigen::AngleAxisd(0.3 + 0.05, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();  // level, heading 3° off
  x.bg.setZero();
  x.ba.setZero();
  return x;
}

Eigen::Matrix<double, kErrorDim, kErrorDim> startCovariance() {
  Eigen::Matrix<double, kErrorDim, 1> s;
  s << Eigen::Vector3d::Constant(0.2), Eigen::Vector3d::Constant(0.1),
      Eigen::Vector3d::Constant(0.1), Eigen::Vector3d::Constant(0.005),
      Eigen::Vector3d::Constant(0.05), Eigen::Vector3d::Constant(0.005);
  return s.cwiseProduct(s).asDiagonal();
}

TEST(TwoStateFilter, ConvergesOnAStandingMachineAndStaysConsistent) {
  Synthetic sim;
  TwoStateFilter f(wrongStart(sim.truth), startCovariance(), sim.noise);
  const double dt = 0.01;
  int inside = 0, counted = 0;
  for (int k = 0; k < 3000; ++k) {
    const ImuPropagation imu = sim.imu(dt);
    f.step(imu, k % 10 == 0 ? sim.gnss() : std::vector<GnssPosition>{}, sim.stance(imu.gyro));
    if (k >= 1000) {  // NEES of position and attitude (6 dof): inside the 95 % bound 12.59
      const BaseState& x = f.state();
      Eigen::Matrix<double, 6, 1> err;
      err << x.r - sim.truth.r, model::rotationLog(sim.truth.R.transpose() * x.R);
      const Eigen::Matrix<double, 6, 6> P = f.covariance().topLeftCorner<6, 6>();
      inside += err.dot(P.llt().solve(err)) <= 12.59;
      ++counted;
    }
  }
  const BaseState& x = f.state();
  EXPECT_LT((x.r - sim.truth.r).norm(), 0.02);
  const Eigen::Vector3d dphi = model::rotationLog(sim.truth.R.transpose() * x.R);
  EXPECT_LT(dphi.head<2>().norm(), 0.2 * M_PI / 180.0);  // roll, pitch
  EXPECT_LT(std::abs(dphi.z()), 0.5 * M_PI / 180.0);     // yaw (two antennas)
  EXPECT_LT(x.v.norm(), 0.03);
  EXPECT_GE(inside, 0.9 * counted) << inside << " of " << counted;
}

TEST(TwoStateFilter, RejectsA2mGnssOutlier) {
  Synthetic sim;
  TwoStateFilter f(sim.truth, startCovariance() * 1e-2, sim.noise);
  const double dt = 0.01;
  for (int k = 0; k < 1000; ++k) {
    const ImuPropagation imu = sim.imu(dt);
    f.step(imu, k % 10 == 0 ? sim.gnss() : std::vector<GnssPosition>{}, sim.stance(imu.gyro));
  }
  const Eigen::Vector3d before = f.state().r;
  const ImuPropagation imu = sim.imu(dt);
  const StepReport report = f.step(imu, sim.gnss(2.0), sim.stance(imu.gyro));
  EXPECT_EQ(report.gnss_used, 1);  // the other antenna's fix is fine
  EXPECT_EQ(report.gnss_rejected, 1);
  EXPECT_EQ(f.gnssRejected(), 1);
  EXPECT_LT((f.state().r - before).norm(), 0.01);
}

TEST(TwoStateFilter, AFilterThatRejectsEveryFixForTheLockoutTimeIsReleasedToTheGnss) {
  // Converged, then the machine is 0.3 m higher than the filter believes (as when the wheel rows
  // dragged it down in the clay): every fix fails the gate. Without a lock-out time it stays
  // 0.3 m off; with 1 s the position and velocity information is released once, and the fixes
  // bring it back. An outlier of one fix does not count as a lock-out, nor does an outage of 2 s
  // right after one.
  const auto run = [](double lockout) {
    Synthetic sim;
    sim.noise.gnss_lockout_s = lockout;
    TwoStateFilter f(sim.truth, startCovariance() * 1e-2, sim.noise);
    const double dt = 0.01;
    for (int k = 0; k < 1000; ++k) {
      const ImuPropagation imu = sim.imu(dt);
      const bool fix =
          k % 10 == 0 && (k <= 400 || k > 600);  // the outage after the outlier at k = 400
      f.step(imu, fix ? sim.gnss(k == 400 ? 2.0 : 0.0) : std::vector<GnssPosition>{},
             sim.stance(imu.gyro));
    }
    EXPECT_EQ(f.gnssReleases(), 0);
    EXPECT_EQ(f.gnssRejected(), 1);
    sim.truth.r.z() += 0.3;
    for (int k = 0; k < 300; ++k) {
      const ImuPropagation imu = sim.imu(dt);
      f.step(imu, k % 10 == 0 ? sim.gnss() : std::vector<GnssPosition>{}, sim.stance(imu.gyro));
    }
    return std::make_pair(std::abs(f.state().r.z() - sim.truth.r.z()), f.gnssReleases());
  };
  const auto [locked_error, locked_releases] = run(std::numeric_limits<double>::infinity());
  EXPECT_GT(locked_error, 0.25);
  EXPECT_EQ(locked_releases, 0);
  const auto [released_error, releases] = run(1.0);
  EXPECT_LT(released_error, 0.02);
  EXPECT_EQ(releases, 1);
}

}  // namespace
}  // namespace walkex::control::estimation
