// The two-state filter on synthetic data with a known truth: a standing machine, noisy IMU with
// biases, two GNSS antennas at 10 Hz, four stance wheels. It converges from a wrong start, keeps
// its covariance consistent, rejects a 2 m GNSS outlier, and is released to the GNSS when it
// has drifted beyond its own covariance.
#include <algorithm>
#include <limits>
#include <random>
#include <string>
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
      Eigen::Vector3d::Constant(0.05), Eigen::Vector3d::Constant(0.005),
      Eigen::Vector2d::Constant(0.3);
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

/// Five seconds standing with fixes at 10 Hz: a filter started at the truth settles.
void standFiveSeconds(Synthetic& sim, TwoStateFilter& f, double dt) {
  for (int k = 0; k < 500; ++k) {
    const ImuPropagation imu = sim.imu(dt);
    f.step(imu, k % 10 == 0 ? sim.gnss() : std::vector<GnssPosition>{}, sim.stance(imu.gyro));
  }
}

// Converged on a standing machine, it then slides sideways on all four wheels at once (a slide
// down a slope in clay), reaching 0.25 m/s in a second and sliding on for seven: every wheel's
// lateral row is wrong by the same, for as long as the slide lasts. With the ground slip as a state
// the filter takes the slide as slip and follows the fixes; as white noise alone (ground_slip
// negligible) it believed the wheels, rejected the fixes and fell behind the machine.
TEST(TwoStateFilter, AMachineSlidingSidewaysOnAllWheelsIsFollowedAndItsSlipLearned) {
  const auto slide = [](double ground_slip) {
    Synthetic sim;
    sim.noise.wheel_lateral = 0.2;  // sensors.yaml's
    sim.noise.gnss_lockout_s = 1.0;
    sim.noise.ground_slip = ground_slip;
    TwoStateFilter f(sim.truth, startCovariance() * 1e-2, sim.noise);
    const double dt = 0.01;
    standFiveSeconds(sim, f, dt);
    const int rejected_before = f.gnssRejected();
    double worst = 0.0;
    for (int k = 0; k < 800; ++k) {
      // Sideways: 0.25 m/s² for the first second (the IMU feels it), then steady at 0.25 m/s.
      const Eigen::Vector3d a =
          k < 100 ? Eigen::Vector3d(-0.25 * sim.truth.R.col(1)) : Eigen::Vector3d::Zero();
      sim.truth.r += sim.truth.v * dt + 0.5 * a * dt * dt;
      sim.truth.v += a * dt;
      ImuPropagation imu = sim.imu(dt);
      imu.specific_force += sim.truth.R.transpose() * a;
      f.step(imu, k % 10 == 0 ? sim.gnss() : std::vector<GnssPosition>{}, sim.stance(imu.gyro));
      worst = std::max(worst, (f.state().r - sim.truth.r).norm());
    }
    struct Result {
      double worst_position_error, slip_error;
      int rejected, releases;
    };
    return Result{worst, (f.state().slip - sim.truth.v.head<2>()).norm(),
                  f.gnssRejected() - rejected_before, f.gnssReleases()};
  };
  const auto with_slip = slide(0.3);
  const auto without = slide(1e-4);
  ::testing::Test::RecordProperty("worst_position_error_mm",
                                  std::to_string(1e3 * with_slip.worst_position_error));
  ::testing::Test::RecordProperty("slip_error_mm_per_s",
                                  std::to_string(1e3 * with_slip.slip_error));
  ::testing::Test::RecordProperty("without_worst_position_error_mm",
                                  std::to_string(1e3 * without.worst_position_error));
  ::testing::Test::RecordProperty("without_fixes_rejected", without.rejected);
  EXPECT_LT(with_slip.worst_position_error, 0.05);
  EXPECT_LT(with_slip.slip_error, 0.03);
  EXPECT_EQ(with_slip.rejected, 0);
  EXPECT_EQ(with_slip.releases, 0);
  EXPECT_GT(without.worst_position_error, 0.15);
  EXPECT_GT(without.rejected, 10);
}

// In a 5 s GNSS outage only the wheels hold the sideways velocity against an accelerometer that
// drifts (here its bias steps by 0.03 m/s² sideways, unknown to the filter): the slip, which only
// the fixes tell from that drift, is held and the wheels' rows go to the velocity. Never held, they
// went to the slip and the estimate drifted with the IMU.
TEST(TwoStateFilter, InAGnssOutageTheSlipIsHeldAndTheWheelsCarryTheVelocity) {
  const auto outage = [](double fix_gap_s) {
    Synthetic sim;
    sim.noise.wheel_lateral = 0.2;  // sensors.yaml's
    sim.noise.ground_slip_fix_gap_s = fix_gap_s;
    TwoStateFilter f(sim.truth, startCovariance() * 1e-2, sim.noise);
    const double dt = 0.01;
    standFiveSeconds(sim, f, dt);
    sim.truth.ba.y() += 0.03;
    for (int k = 0; k < 500; ++k) {
      const ImuPropagation imu = sim.imu(dt);
      f.step(imu, {}, sim.stance(imu.gyro));
    }
    // Sideways, where the wheels hold it (along them, no wheel encoder does).
    return std::abs(sim.truth.R.col(1).dot(f.state().r - sim.truth.r));
  };
  const double held = outage(0.5), never_held = outage(std::numeric_limits<double>::infinity());
  ::testing::Test::RecordProperty("held_sideways_drift_mm", std::to_string(1e3 * held));
  ::testing::Test::RecordProperty("never_held_sideways_drift_mm", std::to_string(1e3 * never_held));
  EXPECT_LT(held, 0.05);
  EXPECT_GT(never_held, 4.0 * held);
}

}  // namespace
}  // namespace walkex::control::estimation
