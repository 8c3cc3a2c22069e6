// The reference clock: the plan's own pace while the base keeps up; slower, with every rate scaled,
// while the base is behind along the plan's direction; for an error across it only beyond
// across_from_m; and back to the plan's pace when waiting brings no progress.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include "walkex/control/reference/reference_clock.hpp"
#include "walkex/control/wheel_speed_controller.hpp"
#include "walkex/model/load.hpp"

namespace walkex::control {
namespace {

constexpr double kDt = 0.01, kSpeed = 0.2;

// 10 s along +x at 0.2 m/s: base, one wheel's contact point and the shovel all move with it.
interface::Reference straightLine() {
  std::vector<interface::ReferencePoint> points;
  for (int k = 0; k <= 1000; ++k) {
    interface::ReferencePoint p;
    p.q = Eigen::VectorXd::Zero(8);
    p.q[0] = kSpeed * k * kDt;
    p.q[6] = 1.0;  // identity quaternion (x y z w)
    p.u = Eigen::VectorXd::Zero(7);
    p.u[0] = kSpeed;
    p.u[6] = 0.5;  // a joint rate
    for (auto& w : p.wheel_velocity) w = Eigen::Vector3d(kSpeed, 0, 0);
    p.shovel_twist << kSpeed, 0, 0, 0, 0, 0.1;
    points.push_back(p);
  }
  return interface::Reference(0.0, kDt, std::move(points));
}

PaceConfig enabled() {
  PaceConfig c;
  c.enabled = true;
  c.error_start_m = 0.01;
  c.error_span_m = 0.03;
  c.min_pace = 0.05;
  c.pace_rate = 2.0;
  c.direction_speed_mps = 0.15;
  c.stall_speed_mps = 0.02;
  c.patience_s = 2.0;
  return c;
}

// One tick with the base at the plan's point plus `offset`, moving at `velocity`: the point paced.
interface::ReferencePoint tick(ReferenceClock& clock, const Eigen::Vector3d& offset,
                               const Eigen::Vector3d& velocity, double now = 0.0) {
  interface::ReferencePoint p;
  clock.sample(p);
  clock.pace(p.q.head<3>() + offset, velocity, {}, {}, now, kDt, p);
  return p;
}

TEST(ReferenceClock, DisabledItIsThePlansOwnClock) {
  const interface::Reference r = straightLine();
  ReferenceClock clock(r, PaceConfig{}, 0.0);
  interface::ReferencePoint p;
  for (int k = 0; k < 300; ++k) {
    clock.sample(p);
    clock.pace(Eigen::Vector3d(-1.0, 0, 0), Eigen::Vector3d::Zero(), {}, {}, 100.0 + k * kDt, kDt,
               p);  // far behind: no matter
    EXPECT_DOUBLE_EQ(p.pace, 1.0);
    EXPECT_DOUBLE_EQ(p.u[0], kSpeed);
    EXPECT_NEAR(p.plan_t, k * kDt, 1e-9);
    EXPECT_DOUBLE_EQ(p.t, 100.0 + k * kDt);  // stamped with the controller's time
  }
  EXPECT_NEAR(clock.time(), 3.0, 1e-9);
}

TEST(ReferenceClock, ABaseBehindSlowsThePlanAndEveryRateWithIt) {
  const interface::Reference r = straightLine();
  ReferenceClock clock(r, enabled(), 0.0);
  interface::ReferencePoint p, plain;
  double tau = 0.0, previous = 1.0;
  for (int k = 0; k < 200; ++k) {
    clock.sample(p);
    r.sample(clock.time(), plain);
    // The base 5 cm behind the plan (beyond e0 + span), crawling after it at 3 cm/s.
    const Eigen::Vector3d base(p.q[0] - 0.05, 0, 0), velocity(0.03, 0, 0);
    clock.pace(base, velocity, {}, {}, k * kDt, kDt, p);
    const double s = p.pace;
    EXPECT_LE(std::abs(s - previous), 2.0 * kDt + 1e-12);  // rate-limited
    previous = s;
    EXPECT_NEAR(p.u[0], s * plain.u[0], 1e-12);
    EXPECT_NEAR(p.u[6], s * plain.u[6], 1e-12);
    EXPECT_NEAR(p.wheel_velocity[2].x(), s * kSpeed, 1e-12);
    EXPECT_NEAR(p.shovel_twist[5], s * 0.1, 1e-12);
    EXPECT_DOUBLE_EQ(p.q[0], plain.q[0]);  // positions are the plan's, at the clock's time
    tau += s * kDt;
    EXPECT_NEAR(clock.time(), tau, 1e-12);
  }
  EXPECT_NEAR(
      p.pace, 0.05,
      1e-12);  // the minimum (1 − 0.95 in floating point), once the rate limit let it get there
  EXPECT_LT(clock.time(), 0.5 * 200 * kDt);
}

TEST(ReferenceClock, AnErrorAcrossThePlansDirectionIsNotWaitedFor) {
  const interface::Reference r = straightLine();
  ReferenceClock clock(r, enabled(), 0.0);
  interface::ReferencePoint p;
  for (int k = 0; k < 100; ++k) {
    p = tick(clock, Eigen::Vector3d(0, 0.08, 0),
             Eigen::Vector3d(kSpeed, 0, 0));  // 8 cm to the side
    EXPECT_DOUBLE_EQ(p.pace, 1.0);
  }
  // Ahead of the plan is not behind either.
  for (int k = 0; k < 100; ++k) {
    p = tick(clock, Eigen::Vector3d(0.08, 0, 0), Eigen::Vector3d(kSpeed, 0, 0));
    EXPECT_DOUBLE_EQ(p.pace, 1.0);
  }
}

TEST(ReferenceClock, WithAcrossFromAnErrorAcrossThePlanBeyondItIsWaitedFor) {
  const interface::Reference r = straightLine();
  PaceConfig c = enabled();
  c.across_from_m = 0.02;
  const auto settled = [&](double side) {  // the pace once the rate limit let it settle
    ReferenceClock clock(r, c, 0.0);
    interface::ReferencePoint p;
    for (int k = 0; k < 200; ++k)
      p = tick(clock, Eigen::Vector3d(0, side, 0), Eigen::Vector3d(kSpeed, 0, 0));
    return p.pace;
  };
  EXPECT_DOUBLE_EQ(settled(0.015), 1.0);  // within across_from_m: as without it
  // 3.5 cm to either side counts as 1.5 cm behind: x = (0.015 − e0) / span = 1/6.
  const double x = 1.0 / 6.0, expected = 1.0 - 0.95 * x * x * (3.0 - 2.0 * x);
  EXPECT_NEAR(settled(0.035), expected, 1e-9);
  EXPECT_NEAR(settled(-0.035), expected, 1e-9);
  EXPECT_NEAR(settled(0.08), 0.05, 1e-12);  // far to the side: the minimum
}

TEST(ReferenceClock, ABaseThatMakesNoProgressIsNotWaitedForeverAndIsPacedAgainOnceItCaughtUp) {
  const interface::Reference r = straightLine();
  ReferenceClock clock(r, enabled(), 0.0);
  interface::ReferencePoint p;
  double slowest = 1.0;
  int k = 0;
  // Held 10 cm behind, not moving: paced down first, then after the patience back to 1.
  for (; k < 400; ++k) {
    p = tick(clock, Eigen::Vector3d(-0.10, 0, 0), Eigen::Vector3d::Zero());
    slowest = std::min(slowest, p.pace);
  }
  EXPECT_LT(slowest, 0.1);
  EXPECT_DOUBLE_EQ(p.pace, 1.0);
  // Still behind, the clock keeps the plan's pace ...
  p = tick(clock, Eigen::Vector3d(-0.10, 0, 0), Eigen::Vector3d(0.1, 0, 0));
  EXPECT_DOUBLE_EQ(p.pace, 1.0);
  // ... until the base is back within e0; then a lag slows it again.
  p = tick(clock, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kSpeed, 0, 0));
  for (int j = 0; j < 50; ++j) {
    p = tick(clock, Eigen::Vector3d(-0.05, 0, 0), Eigen::Vector3d(0.05, 0, 0));
  }
  EXPECT_LT(p.pace, 0.5);
}

TEST(ReferenceClock, FinishesAtTheReferencesEndAndRejectsAClockThatCouldStop) {
  const interface::Reference r = straightLine();
  ReferenceClock clock(r, enabled(), 0.0);
  interface::ReferencePoint p;
  int k = 0;
  for (; !clock.finished() && k < 5000; ++k) {
    p = tick(clock, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kSpeed, 0, 0));
  }
  EXPECT_EQ(k, 1000);  // on the plan all along: exactly the plan's ticks
  PaceConfig c = enabled();
  c.min_pace = 0.0;
  EXPECT_THROW(ReferenceClock(r, c, 0.0), std::invalid_argument);
}

// The machine standing still for 10 s but for two swings, back to back: RH (2–5 s), then LH
// (5–8 s; lifting as RH lands), each turning its HAA at 0.2 rad/s.
struct SwingPlan {
  model::Model model = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  std::array<int, 2> joints{model.jointId("RH_HAA"), model.jointId("LH_HAA")};
  int joint = joints[0];
  interface::Reference reference = make();
  interface::Reference make() const {
    std::vector<interface::ReferencePoint> points;
    for (int k = 0; k <= 1000; ++k) {
      const double t = k * kDt;
      interface::ReferencePoint p(model);
      p.q = model.nominalConfiguration();
      p.u = Eigen::VectorXd::Zero(model.nu());
      for (int i = 0; i < 2; ++i) {
        const int leg = i == 0 ? 3 : 2;                                 // RH, LH
        const double a = i == 0 ? 2.0 : 4.995, b = i == 0 ? 5.0 : 8.0;  // no sample with both down
        const model::Joint& j = model.joint(joints[i]);
        p.stance[leg] = !(t > a && t < b);
        p.q[j.q_index] = 0.2 * std::clamp(t - a, 0.0, 3.0);
        p.u[j.u_index] = p.stance[leg] ? 0.0 : 0.2;
      }
      points.push_back(p);
    }
    return interface::Reference(0.0, kDt, std::move(points));
  }
  /// The measured joints: both HAA `behind` the clock's point, moving at `rate`; the rest unknown.
  interface::ReferencePoint tick(ReferenceClock& clock, double behind, double rate) const {
    interface::ReferencePoint p(model);
    clock.sample(p);
    Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nJoints(), std::nan("")), qd = q;
    for (int j : joints) {
      q[j] = p.q[model.joint(j).q_index] - behind;
      qd[j] = rate;
    }
    clock.pace(p.q.head<3>(), Eigen::Vector3d::Zero(), q, qd, 0.0, kDt, p);
    return p;
  }
};

TEST(ReferenceClock, WithALeverASwingingLegsJointBehindItsPlanSlowsTheClock) {
  const SwingPlan plan;
  PaceConfig c = enabled();
  c.limb_lever_m = 1.0;
  ReferenceClock clock(plan.reference, c, 0.0, &plan.model);
  interface::ReferencePoint p;
  // In stance the leg's joints are not waited for (the base is on its plan) ...
  for (int k = 0; k < 150; ++k) {
    p = plan.tick(clock, 0.05, 0.0);
    EXPECT_DOUBLE_EQ(p.pace, 1.0);
  }
  while (p.stance[3]) p = plan.tick(clock, 0.0, 0.0);
  // ... in swing 0.05 rad behind, at 1 m a lag of 5 cm: the plan waits, and the joint's rate
  // reference is scaled with it.
  for (int k = 0; k < 100; ++k) p = plan.tick(clock, 0.05, 0.1);
  EXPECT_NEAR(p.pace, c.min_pace, 1e-9);
  EXPECT_NEAR(p.u[plan.model.joint(plan.joint).u_index], 0.2 * c.min_pace, 1e-12);
  // Without the lever only the base counts.
  c.limb_lever_m = 0.0;
  ReferenceClock base_only(plan.reference, c, 0.0, &plan.model);
  for (int k = 0; k < 400; ++k) {
    p = plan.tick(base_only, 0.05, 0.1);
    EXPECT_DOUBLE_EQ(p.pace, 1.0);
  }
  c.limb_lever_m = 1.0;
  EXPECT_THROW(ReferenceClock(plan.reference, c, 0.0),
               std::invalid_argument);  // it needs the model's legs
}

TEST(ReferenceClock, WithALeverANoisyJointThatGetsNowhereIsGivenUpOnAndTheNextSwingIsWaitedFor) {
  const SwingPlan plan;
  PaceConfig c = enabled();
  c.limb_lever_m = 1.0;
  ReferenceClock clock(plan.reference, c, 0.0, &plan.model);
  interface::ReferencePoint p = plan.tick(clock, 0.0, 0.0);
  while (p.stance[3]) p = plan.tick(clock, 0.0, 0.0);
  // RH's joint 0.05 rad behind, its encoder rate ±0.3 rad/s tick by tick: nowhere on average.
  // Its progress is the low-passed rate, so the guard gives up after its patience.
  double slowest = 1.0;
  for (int k = 0; k < 400; ++k) {
    p = plan.tick(clock, 0.05, k % 2 ? 0.3 : -0.3);
    slowest = std::min(slowest, p.pace);
  }
  EXPECT_LT(slowest, 0.1);
  EXPECT_DOUBLE_EQ(p.pace, 1.0);
  ASSERT_FALSE(p.stance[3]);  // still RH's swing
  // LH lifts as RH lands, its joint behind too, so the lag never falls below e0: only the new
  // contact phase makes the clock wait for a limb again.
  for (p = plan.tick(clock, 0.05, 0.1); !p.stance[3]; p = plan.tick(clock, 0.05, 0.1))
    ASSERT_DOUBLE_EQ(p.pace, 1.0);  // given up: RH's swing at the plan's pace
  ASSERT_FALSE(p.stance[2]);
  for (int k = 0; k < 100; ++k) p = plan.tick(clock, 0.05, 0.1);
  EXPECT_LT(p.pace, 0.1);
}

TEST(ReferenceClock, AReferenceOnEveryWheelIsADriveAndOneThatStepsIsNot) {
  const interface::Reference drive = straightLine();
  EXPECT_TRUE(drive.drive());
  interface::ReferencePoint p;
  drive.sample(1.0, p);
  EXPECT_TRUE(p.drive);
  std::vector<interface::ReferencePoint> points = drive.points();
  points[500].stance[2] = false;  // one leg lifted for one tick
  const interface::Reference steps(0.0, kDt, points);
  EXPECT_FALSE(steps.drive());
  steps.sample(1.0, p);
  EXPECT_FALSE(p.drive);
}

TEST(ReferenceClock, ADriveIsNeverSlowedBelowDriveMinPace) {
  const interface::Reference r = straightLine();
  PaceConfig c = enabled();
  c.drive_min_pace = 0.6;
  ReferenceClock clock(r, c, 0.0);
  interface::ReferencePoint p;
  for (int k = 0; k < 200; ++k) p = tick(clock, Eigen::Vector3d(-0.2, 0, 0), {kSpeed, 0, 0});
  EXPECT_NEAR(p.pace, 0.6, 1e-12);  // 0.2 m behind would be min_pace (0.05) for a plan that steps
  EXPECT_FALSE(clock.holding());
}

TEST(ReferenceClock, AStallEndsInAHoldWhereTheMachineStands) {
  const interface::Reference r = straightLine();
  PaceConfig c = enabled();
  c.hold_lag_m = 0.3;
  c.hold_across_m = 0.2;
  c.hold_after_s = 1.0;
  ReferenceClock clock(r, c, 0.0);
  interface::ReferencePoint p;
  // The machine stuck at the start, turned 10° left: the plan runs on (at min_pace) until it is
  // 0.3 m ahead, then a second more.
  const Eigen::Vector3d stuck(0.0, 0.05, 0.0);
  const double yaw = 10.0 * M_PI / 180.0;
  double t = 0.0;
  while (!clock.holding() && t < 600.0) {
    clock.sample(p);
    clock.pace(stuck, Eigen::Vector3d::Zero(), {}, {}, t, kDt, p, yaw);
    t += kDt;
  }
  ASSERT_TRUE(clock.holding());
  const double held_at = clock.time();
  EXPECT_GT(held_at, 0.3);  // the plan had gone 0.3 m
  EXPECT_NEAR(clock.holdStart(), t - kDt, 1e-9);
  for (int k = 0; k < 100; ++k) {
    clock.sample(p);
    clock.pace(stuck, Eigen::Vector3d::Zero(), {}, {}, t, kDt, p, yaw);
    t += kDt;
  }
  EXPECT_DOUBLE_EQ(clock.time(), held_at);  // frozen
  EXPECT_DOUBLE_EQ(p.pace, 0.0);
  EXPECT_NEAR(p.q[0], stuck.x(), 1e-12);  // the plan's point moved to the machine
  EXPECT_NEAR(p.q[1], stuck.y(), 1e-12);
  const Eigen::Quaterniond q(p.q[6], p.q[3], p.q[4], p.q[5]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), yaw, 1e-12);  // and turned to its heading
  EXPECT_TRUE(p.u.isZero());
  for (const auto& w : p.wheel_velocity) EXPECT_TRUE(w.isZero());
  EXPECT_TRUE(p.shovel_twist.isZero());
}

// A drive's clock (never slowed) that holds a base `lag` behind its plan for a second.
PaceConfig driveHeldAt(double lag) {
  PaceConfig c = enabled();
  c.drive_min_pace = 1.0;
  c.hold_lag_m = lag;
  c.hold_after_s = 1.0;
  return c;
}

// Up to `ticks` ticks from `t`, the base at `base` moving at `velocity` (and carried along by it
// where it is finite), until the clock holds; returns the time after the last tick.
double paceUntilHeld(ReferenceClock& clock, interface::ReferencePoint& p, Eigen::Vector3d& base,
                     const Eigen::Vector3d& velocity, int ticks, double t) {
  for (int k = 0; k < ticks && !clock.holding(); ++k, t += kDt) {
    clock.sample(p);
    clock.pace(base, velocity, {}, {}, t, kDt, p);
    if (velocity.allFinite()) base += velocity * kDt;
  }
  return t;
}

TEST(ReferenceClock, ABaseThatKeepsUpIsNeverHeld) {
  const interface::Reference r = straightLine();
  PaceConfig c = enabled();
  c.hold_lag_m = 0.3;
  c.hold_across_m = 0.2;
  ReferenceClock clock(r, c, 0.0);
  interface::ReferencePoint p;
  // 0.25 m behind and 0.15 m aside for 5 s: off the plan, but within both limits.
  for (int k = 0; k < 500; ++k) p = tick(clock, Eigen::Vector3d(-0.25, 0.15, 0), {kSpeed, 0, 0});
  EXPECT_FALSE(clock.holding());
  EXPECT_GT(clock.time(), 0.0);
}

TEST(ReferenceClock, ABaseFarBehindIsHeldOnlyOnceItStopsGettingAnywhere) {
  const interface::Reference r = straightLine();
  const PaceConfig c = driveHeldAt(0.3);  // the plan runs on at its pace as the base falls behind
  ReferenceClock clock(r, c, 0.0);
  interface::ReferencePoint p;
  // The base creeps at a quarter of the plan's speed: 0.3 m behind after 2 s, 1.2 m after 8 s.
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  const Eigen::Vector3d creep(0.25 * kSpeed, 0.0, 0.0);
  double t = paceUntilHeld(clock, p, base, creep, 800, 0.0);
  ASSERT_FALSE(clock.holding());
  EXPECT_GT(p.q[0] - base.x(), 1.0);  // far beyond hold_lag_m, and still not held
  // It stops (its speed noisy about zero, within the stall speed): held about a second later,
  // once the filtered speed has fallen below the stall speed.
  const double stopped_at = t;
  for (int k = 0; k < 300 && !clock.holding(); ++k, t += kDt) {
    clock.sample(p);
    const double noise = (k % 2 ? 1.0 : -1.0) * 0.5 * c.stall_speed_mps;
    clock.pace(base, Eigen::Vector3d(noise, 0, 0), {}, {}, t, kDt, p);
  }
  ASSERT_TRUE(clock.holding());
  EXPECT_GT(clock.holdStart() - stopped_at, c.hold_after_s);
  EXPECT_LT(clock.holdStart() - stopped_at, c.hold_after_s + 1.0);
}

TEST(ReferenceClock, ABaseThatCreepsOnIsHeldOnceItIsTooFarBehindWhateverItsProgress) {
  const interface::Reference r = straightLine();
  PaceConfig c = driveHeldAt(0.3);
  c.hold_lag_max_m = 0.6;
  ReferenceClock clock(r, c, 0.0);
  interface::ReferencePoint p;
  // Creeping at a quarter of the plan's speed, it falls 0.15 m behind a second: 0.6 m at 4 s.
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  paceUntilHeld(clock, p, base, Eigen::Vector3d(0.25 * kSpeed, 0.0, 0.0), 800, 0.0);
  ASSERT_TRUE(clock.holding());
  EXPECT_NEAR(clock.holdStart(), 0.6 / (0.75 * kSpeed) + c.hold_after_s, 0.1);
  // A bound below the stall's own lag would leave progress nothing to judge: refused.
  c.hold_lag_max_m = 0.2;
  EXPECT_THROW(ReferenceClock(r, c, 0.0), std::invalid_argument);
}

TEST(ReferenceClock, ABaseThatCreepsOnOverAWheelStoppedAtAStepIsHeld) {
  const interface::Reference r = straightLine();
  const PaceConfig c = driveHeldAt(0.3);
  // The base creeps at a quarter of the plan's speed, its legs swinging back over the front
  // wheels, which stand at the step; the hind ones creep with the base.
  const Eigen::Vector3d creep(0.25 * kSpeed, 0.0, 0.0);
  std::array<Eigen::Vector3d, interface::kLegs> hubs{Eigen::Vector3d::Zero(),
                                                     Eigen::Vector3d::Zero(), creep, creep};
  const auto heldAfter = [&](bool hubs_known) {
    ReferenceClock clock(r, c, 0.0);
    interface::ReferencePoint p;
    Eigen::Vector3d base = Eigen::Vector3d::Zero();
    if (hubs_known) clock.setHubVelocities(hubs);  // kept until set again
    paceUntilHeld(clock, p, base, creep, 800, 0.0);
    return clock.holding() ? clock.holdStart() : std::numeric_limits<double>::infinity();
  };
  // 0.3 m behind after 2 s, then a second: held at about 3 s, as a base that stands would be.
  EXPECT_NEAR(heldAfter(true), 2.0 + c.hold_after_s, 0.1);
  EXPECT_FALSE(std::isfinite(heldAfter(false)));  // the base's speed alone: never held
  hubs = {creep, creep, creep, creep};
  EXPECT_FALSE(std::isfinite(heldAfter(true)));  // every hub creeping with it: not held either
}

TEST(ReferenceClock, ANonFiniteSpeedNeitherHoldsNorKeepsAStallFromBeingHeld) {
  const interface::Reference r = straightLine();
  const PaceConfig c = driveHeldAt(0.3);
  ReferenceClock clock(r, c, 0.0);
  interface::ReferencePoint p;
  Eigen::Vector3d stuck = Eigen::Vector3d::Zero();
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  // A second of NaN speeds (a dropped estimate) while the plan runs away from the base.
  const double t = paceUntilHeld(clock, p, stuck, nan, 100, 0.0);
  EXPECT_FALSE(clock.holding());
  // Then the base reads as standing: held a second after the plan is 0.3 m ahead (at 1.5 s).
  paceUntilHeld(clock, p, stuck, Eigen::Vector3d::Zero(), 600, t);
  ASSERT_TRUE(clock.holding());
  EXPECT_NEAR(clock.holdStart(), 0.3 / kSpeed + c.hold_after_s, 0.1);
}

TEST(WheelSpeedController, APacedPlanStillPushesItsRollingWheelsPastTheDeadBand) {
  // Played at a tenth of its pace, a plan rolling a wheel at 0.2 m/s asks 0.02 m/s: whether the
  // wheel is pushed past the valves' band follows the plan's own speed (0.2 m/s: rolling, the gate
  // fully open), not the paced one (0.032 rad/s, below the gate's 0.05 rad/s).
  WheelSpeedGains g;
  g.radius = 0.6296;  // HEAP's wheel: the rad/s above
  g.kp = g.ki = 0.0;
  g.dead_band = 0.08;
  g.dead_band_width = 0.05;
  WheelSpeedController paced(g), unpaced(g);
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), o = Eigen::Vector3d::Zero();
  const double s = 0.1;
  const double w = s * 0.2 / g.radius;  // the paced feed-forward, rad/s
  const double with_pace = paced.update(0, o, ex, o, Eigen::Vector3d(s * 0.2, 0, 0), true, kDt, s);
  const double without = unpaced.update(0, o, ex, o, Eigen::Vector3d(s * 0.2, 0, 0), true, kDt);
  EXPECT_NEAR(with_pace, w + 0.08 * g.speed_limit * std::tanh(w / 0.05), 1e-12);
  const double gate = w / 0.05;  // what the paced speed alone would open
  EXPECT_NEAR(without, w + gate * 0.08 * g.speed_limit * std::tanh(w / 0.05), 1e-12);
  EXPECT_GT(with_pace, without + 0.05);
}

}  // namespace
}  // namespace walkex::control
