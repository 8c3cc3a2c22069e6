// Step responses of the actuator models show their dead time, time constant, saturation, flow
// limit, friction and dead band, with the parameters of machine.yaml.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "walkex/common/config/field.hpp"
#include "walkex/model/load.hpp"
#include "walkex/twin/hydraulic_actuators.hpp"

namespace walkex::twin {
namespace {

constexpr double kDt = 1e-3;

const model::MachineConfig& machine() {
  static const model::MachineConfig m = model::loadMachineConfig(model::defaultMachinePath());
  return m;
}
TorqueActuatorParams torque(const char* joint) {
  return torqueActuatorParams(*machine().find(joint), machine().source);
}
VelocityActuatorParams velocity(const char* joint) {
  return velocityActuatorParams(*machine().find(joint), machine().source);
}

TEST(TorqueActuator, StepShowsDeadTimeAndTimeConstant) {
  const TorqueActuatorParams p = torque("BOOM");
  TorqueActuator a(p, kDt);
  const double F = 1e5;
  int first = -1;
  double at_tau = 0.0;
  const int n_dead = static_cast<int>(std::lround(p.dead_time_s / kDt));
  const int n_tau = static_cast<int>(std::lround(p.pressure_time_constant_s / kDt));
  for (int k = 0; k < 1000; ++k) {
    a.step(F, 0.0);
    if (first < 0 && a.pressureTorque() > 0.0) first = k;
    if (k == n_dead + n_tau - 1) at_tau = a.pressureTorque();
  }
  EXPECT_EQ(first, n_dead);                             // nothing moves before the dead time
  EXPECT_NEAR(at_tau / F, 1.0 - std::exp(-1.0), 0.01);  // 63 % one time constant later
  EXPECT_NEAR(a.pressureTorque(), F, 1e-6 * F);
}

TEST(TorqueActuator, SaturatesAtTheEffortLimit) {
  const TorqueActuatorParams p = torque("BOOM");
  TorqueActuator a(p, kDt);
  double peak = 0.0;
  for (int k = 0; k < 2000; ++k) {
    a.step(3.0 * p.effort_limit, 0.0);
    peak = std::max(peak, a.pressureTorque());
  }
  EXPECT_LE(peak, p.effort_limit);
  EXPECT_NEAR(peak, p.effort_limit, 1e-6 * p.effort_limit);
}

TEST(TorqueActuator, CannotPushFasterThanItsFlow) {
  const TorqueActuatorParams p = torque("LF_HFE");
  TorqueActuator a(p, kDt);
  for (int k = 0; k < 1000; ++k) a.step(1e5, 0.0);
  const double v = p.flow_limited_speed;
  EXPECT_NEAR(a.step(1e5, v) + a.lastFriction(), 0.0, 1e-6);  // no push left at the limit
  EXPECT_NEAR(a.step(1e5, 0.5 * v) + a.lastFriction(), 0.75e5,
              1e-3);                                           // half way: the orifice's 1 − ¼
  EXPECT_NEAR(a.step(1e5, -v) + a.lastFriction(), 1e5, 1e-3);  // pushing against motion: all
}

/// A single joint of inertia `m` driven by an actuator: semi-implicit Euler as in the twin.
struct Slider {
  TorqueActuator actuator;
  double m, x = 0.0, v = 0.0;
  double step(double command, double external = 0.0) {
    const double f = actuator.step(command, v) + external;
    v += kDt * f / m;
    x += kDt * v;
    return f;
  }
};

TorqueActuatorParams withInertia(TorqueActuatorParams p, double inertia) {
  p.inertia = inertia;
  return p;
}

TEST(TorqueActuator, SticksBelowBreakawayAndSlidesAbove) {
  // A steer joint (the lightest leg joint) commanded for 2 s with 90 % of the breakaway torque
  // (the pressure rises through its lag) moves only by the seals' elastic presliding travel;
  // with 110 % it slides away.
  const TorqueActuatorParams p = withInertia(torque("LF_STEER"), 60.0);
  Slider below{TorqueActuator(p, kDt), p.inertia}, above{TorqueActuator(p, kDt), p.inertia};
  for (int k = 0; k < 2000; ++k) {
    below.step(0.9 * p.static_friction);
    above.step(1.1 * p.static_friction);
  }
  EXPECT_LT(std::abs(below.x),
            2.0 * p.presliding_displacement);  // elastic travel plus a little plastic
  EXPECT_LT(std::abs(below.v), 1e-6);
  EXPECT_GT(above.x, 100.0 * p.presliding_displacement);
}

TEST(TorqueActuator, SlidingFrictionSettlesOnTheStribeckCurve) {
  TorqueActuator a(withInertia(torque("TELE"), 571.0), kDt);
  for (double v : {0.002, 0.01, 0.2, -0.05}) {
    for (int k = 0; k < 5000; ++k) a.step(0.0, v);  // z settles over a few presliding travels
    EXPECT_NEAR(a.lastFriction(), a.friction(v), 1e-6 * std::abs(a.friction(v))) << v;
  }
}

TEST(TorqueActuator, TelescopeStickSlipsWhenDraggedSlowly) {
  // The classic stick-slip rig: TELE's slide pulled through a spring whose far end moves at
  // 2 mm/s (breakaway after 0.75 s). It sticks while the spring winds up to breakaway, then
  // slips in a short jerk much faster than the drive, again and again.
  const TorqueActuatorParams p = withInertia(torque("TELE"), 571.0);
  Slider s{TorqueActuator(p, kDt), p.inertia};
  const double spring = 1e7, drive = 0.002;  // N/m, m/s
  int slips = 0;
  bool slipping = false;
  double peak_pull = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double pull = spring * (drive * k * kDt - s.x);
    s.step(0.0, pull);
    peak_pull = std::max(peak_pull, pull);
    if (!slipping && s.v > 5.0 * drive) ++slips;
    slipping = s.v > 5.0 * drive;
  }
  EXPECT_GE(slips, 10);                           // one jerk per ≈ 1.5 s
  EXPECT_GT(peak_pull, 0.9 * p.static_friction);  // it holds until close to breakaway
}

TEST(TorqueActuator, SmoothFrictionWithoutAStribeckDipDoesNotStickSlip) {
  // The same rig with breakaway = Coulomb: the slide follows the drive smoothly.
  TorqueActuatorParams p = withInertia(torque("TELE"), 571.0);
  p.static_friction = p.coulomb_friction;
  Slider s{TorqueActuator(p, kDt), p.inertia};
  const double spring = 1e7, drive = 0.002;
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 20000; ++k) {
    s.step(0.0, spring * (drive * k * kDt - s.x));
    if (k >= 5000) lo = std::min(lo, s.v), hi = std::max(hi, s.v);
  }
  EXPECT_NEAR(lo, drive, 0.2 * drive);
  EXPECT_NEAR(hi, drive, 0.2 * drive);
}

TEST(TorqueActuator, FrictionIsCoulombViscousWithAStribeckRise) {
  const TorqueActuatorParams p = torque("TELE");
  TorqueActuator a(p, kDt);
  const double vs = p.stribeck_velocity;
  // Sliding: Coulomb + viscous, odd in the speed.
  EXPECT_NEAR(a.friction(0.2), p.coulomb_friction + p.viscous_friction * 0.2,
              1e-6 * p.coulomb_friction);
  EXPECT_NEAR(a.friction(-0.2), -a.friction(0.2), 1e-9);
  // Near standstill it rises towards breakaway: the dip that makes stick-slip.
  const double near = a.friction(0.3 * vs) - p.viscous_friction * 0.3 * vs;
  EXPECT_GT(near, p.coulomb_friction + 0.8 * (p.static_friction - p.coulomb_friction));
  EXPECT_LE(near, p.static_friction);
  EXPECT_EQ(a.friction(0.0), 0.0);
}

TEST(TorqueActuator, WeakActuatorFault) {
  TorqueActuator a(torque("BOOM"), kDt);
  a.setStrength(0.5);
  double out = 0.0;
  for (int k = 0; k < 1000; ++k) out = a.step(1e5, 0.0);
  EXPECT_NEAR(out, 0.5e5, 1.0);
}

TEST(VelocityActuator, StepShowsDeadBandMapLagAndGainError) {
  const VelocityActuatorParams p = velocity("LF_WHEEL");
  // Below the dead band nothing moves.
  VelocityActuator a(p, kDt);
  for (int k = 0; k < 2000; ++k) a.step(0.5 * p.dead_band, 0.0);
  EXPECT_EQ(a.deliveredSpeed(), 0.0);
  // A step of half current: dead time, then the lag towards the true map's value.
  VelocityActuator b(p, kDt);
  const double current = VelocityActuator::valveCurrent(0.5 * p.velocity_limit, p.velocity_limit);
  EXPECT_DOUBLE_EQ(current, 0.5);
  const double expected = (1 + p.gain_error) *
                          std::pow((0.5 - p.dead_band) / (1 - p.dead_band), p.flow_exponent) *
                          p.velocity_limit;
  EXPECT_NEAR(b.trueSpeed(current), expected, 1e-12);
  const int n_dead = static_cast<int>(std::lround(p.dead_time_s / kDt));
  const int n_tau = static_cast<int>(std::lround(p.lag_time_constant_s / kDt));
  int first = -1;
  double at_tau = 0.0;
  for (int k = 0; k < 3000; ++k) {
    b.step(current, 0.0);
    if (first < 0 && b.deliveredSpeed() > 0.0) first = k;
    if (k == n_dead + n_tau - 1) at_tau = b.deliveredSpeed();
  }
  EXPECT_EQ(first, n_dead);
  EXPECT_NEAR(at_tau / expected, 1.0 - std::exp(-1.0), 0.01);
  EXPECT_NEAR(b.deliveredSpeed(), expected, 1e-6);
  // The controller's calibration is off: half the command does not give half the speed.
  EXPECT_GT(std::abs(expected - 0.5 * p.velocity_limit), 0.05 * p.velocity_limit);
}

TEST(VelocityActuator, SaturatesAndDroopsUnderLoad) {
  const VelocityActuatorParams p = velocity("TURN");
  VelocityActuator free(p, kDt), loaded(p, kDt);
  for (int k = 0; k < 5000; ++k) {
    free.step(VelocityActuator::valveCurrent(5.0 * p.velocity_limit, p.velocity_limit), 0.0);
    loaded.step(1.0, p.effort_limit);
  }
  EXPECT_NEAR(free.deliveredSpeed(), (1 + p.gain_error) * p.velocity_limit, 1e-9);
  EXPECT_NEAR(loaded.deliveredSpeed(), (1 - p.load_droop) * free.deliveredSpeed(), 1e-9);
}

TEST(ActuatorParams, MissingKeyNamesFileJointAndKey) {
  model::JointActuation j = *machine().find("BOOM");
  j.hydraulics.stribeck_velocity.reset();
  try {
    torqueActuatorParams(j, "machine.yaml");
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("joints.BOOM.hydraulics.stribeck_velocity"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("machine.yaml:"));
  }
}

// The ranges are machine.yaml's reader's: a value out of range never reaches the twin.
TEST(ActuatorParams, OutOfRangeValuesAreRefusedWhereTheFileSaysThem) {
  std::ifstream in(model::defaultMachinePath());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const auto errorOf = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      model::parseMachineConfig(t, "machine.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(errorOf("dead_band: 0.08", "dead_band: 1.5"),
              ::testing::HasSubstr(
                  "hydraulics_presets.velocity_motor.dead_band: expected a number in [0, 0.9]"));
  EXPECT_THAT(errorOf("static_friction: 4000.0", "static_friction: 1000.0"),
              ::testing::HasSubstr("static_friction: expected at least coulomb_friction"));
  EXPECT_THAT(errorOf("flow_limited_speed: 0.35\n  DIPPER", "flow_limited_speed: -1\n  DIPPER"),
              ::testing::HasSubstr("joints.BOOM.hydraulics.flow_limited_speed"));
}

}  // namespace
}  // namespace walkex::twin
