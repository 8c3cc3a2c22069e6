// The controller's flow compensation against the twin's hydraulic actuator: a pushing cylinder
// at a steady speed delivers the torque that was wanted, not (1 − (v/v_max)²) of it.
#include <gtest/gtest.h>

#include "walkex/control/flow_compensation.hpp"
#include "walkex/twin/hydraulic_actuators.hpp"

namespace walkex::control {
namespace {

/// What a frictionless leg cylinder delivers after 1 s of a held command at a steady speed.
double delivered(double command, double velocity) {
  twin::TorqueActuatorParams p;
  p.effort_limit = 150000.0;
  p.flow_limited_speed = 0.5;
  twin::TorqueActuator a(p, 0.001);
  double out = 0.0;
  for (int k = 0; k < 1000; ++k) out = a.step(command, velocity);
  return out;
}

TEST(FlowCompensation, APushingCylinderDeliversTheWantedTorque) {
  const double wanted = 10000.0;
  for (double v : {0.1, 0.3, 0.4, -0.3}) {
    const double t = v > 0.0 ? wanted : -wanted;
    EXPECT_NEAR(delivered(flowCompensated(t, v, 0.5, 4.0), v), t, 1e-6 * wanted) << v;
    // Uncompensated, the valve's pressure drop takes its share.
    EXPECT_LT(std::abs(delivered(t, v)), 0.97 * wanted) << v;
  }
}

TEST(FlowCompensation, BrakingIsLeftAloneAndTheGainIsCapped) {
  // Against the motion the valve meters out: no pressure drop to make up for.
  EXPECT_EQ(flowCompensated(-8000.0, 0.3, 0.5, 4.0), -8000.0);
  EXPECT_NEAR(delivered(-8000.0, 0.3), -8000.0, 1e-6 * 8000.0);
  // Near the flow-limited speed the factor vanishes: at most max_gain times the wanted torque.
  EXPECT_DOUBLE_EQ(flowCompensated(1000.0, 0.49, 0.5, 4.0), 4000.0);
  EXPECT_DOUBLE_EQ(flowCompensated(1000.0, 0.7, 0.5, 4.0), 4000.0);
  // A gain of 1 is no compensation; standing still neither.
  EXPECT_EQ(flowCompensated(1000.0, 0.3, 0.5, 1.0), 1000.0);
  EXPECT_EQ(flowCompensated(1000.0, 0.0, 0.5, 4.0), 1000.0);
}

}  // namespace
}  // namespace walkex::control
