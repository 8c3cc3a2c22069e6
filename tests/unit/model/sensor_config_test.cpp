// sensors.yaml: HEAP's file parses to what it says; bad files fail on one line naming the field.
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/model/sensor_config.hpp"

namespace walkex::model {
namespace {

using ::testing::HasSubstr;

TEST(SensorConfig, HeapFileHasTwoCabinAntennasAndBothImus) {
  const SensorConfig c = loadSensorConfig(defaultSensorPath());
  ASSERT_EQ(c.gnss.antennas.size(), 2u);
  for (const auto& a : c.gnss.antennas) EXPECT_EQ(a.frame, "CABIN");
  EXPECT_NEAR((c.gnss.antennas[0].position - c.gnss.antennas[1].position).norm(), 1.8, 1e-12);
  EXPECT_GT(c.imus.chassis.gyro_noise, 0.0);
  EXPECT_GT(c.imus.cabin.accelerometer_bias, 0.0);
  EXPECT_DOUBLE_EQ(c.gnss.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(c.joints.latency_s, 0.01);
}

std::string withReplaced(const std::string& from, const std::string& to) {
  std::string text =
      R"(joints: {latency_s: 0.01, encoder_noise: 1.0e-5, encoder_velocity_noise: 1.0e-3, effort_noise: 0.01}
imus:
  averaging_window_s: 0.01
  chassis: {gyro_noise: 1.0e-3, accelerometer_noise: 0.02, gyro_bias: 1.0e-4, accelerometer_bias: 0.01}
  cabin: {gyro_noise: 1.0e-3, accelerometer_noise: 0.02, gyro_bias: 1.0e-4, accelerometer_bias: 0.01}
gnss:
  rate_hz: 20
  noise_m: 0.01
  antennas:
    - {frame: CABIN, position: [0, 0, 1]}
estimator: {gyro_bias_walk: 1.0e-5, accelerometer_bias_walk: 1.0e-4, wheel_lateral_velocity_noise: 0.05,
            wheel_normal_velocity_noise: 0.05, gnss_gate_chi2: 16.27, wheel_gate_chi2: 10.83, iterations: 2, alignment_s: 1.0}
)";
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string errorOf(const std::string& text) {
  try {
    parseSensorConfig(text, "s.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SensorConfig, ParsesAValidFile) {
  const SensorConfig c = parseSensorConfig(withReplaced("rate_hz: 20", "rate_hz: 20"), "s.yaml");
  EXPECT_DOUBLE_EQ(c.gnss.rate_hz, 20.0);
  ASSERT_EQ(c.gnss.antennas.size(), 1u);
  EXPECT_DOUBLE_EQ(c.gnss.antennas[0].position.z(), 1.0);
  EXPECT_DOUBLE_EQ(c.estimator.wheel_gate_chi2, 10.83);
  EXPECT_EQ(c.estimator.iterations, 2);
  // The GNSS lock-out time: optional, never without it; HEAP's file sets it.
  EXPECT_EQ(c.estimator.gnss_lockout_s, std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(
      parseSensorConfig(withReplaced("iterations: 2", "gnss_lockout_s: 1.5, iterations: 2"),
                        "s.yaml")
          .estimator.gnss_lockout_s,
      1.5);
  EXPECT_THAT(errorOf(withReplaced("iterations: 2", "gnss_lockout_s: -1, iterations: 2")),
              HasSubstr("estimator.gnss_lockout_s: expected a number in"));
  EXPECT_DOUBLE_EQ(loadSensorConfig(defaultSensorPath()).estimator.gnss_lockout_s, 1.0);
}

TEST(SensorConfig, BadFilesNameFileLineAndField) {
  EXPECT_THAT(errorOf(withReplaced("rate_hz: 20", "rate_hz: fast")),
              HasSubstr("s.yaml:7: gnss.rate_hz"));
  EXPECT_THAT(errorOf(withReplaced("noise_m: 0.01", "noise_m: -1")),
              HasSubstr("gnss.noise_m: expected a number in"));
  EXPECT_THAT(errorOf(withReplaced("effort_noise: 0.01", "effort_noise: 0.01, extra: 1")),
              HasSubstr("joints.extra: unknown key"));
  EXPECT_THAT(errorOf(withReplaced("position: [0, 0, 1]", "position: [0, 1]")),
              HasSubstr("gnss.antennas[0].position: expected [x, y, z]"));
  EXPECT_THAT(errorOf(withReplaced("gyro_bias: 1.0e-4, accelerometer_bias: 0.01}\ngnss",
                                   "gyro_bias: .nan, accelerometer_bias: 0.01}\ngnss")),
              HasSubstr("imus.cabin.gyro_bias"));
  EXPECT_THAT(errorOf(withReplaced("  cabin:", "  cab:")), HasSubstr("imus.cab: unknown key"));
  EXPECT_THAT(errorOf("joints: ["), HasSubstr("s.yaml:"));
  EXPECT_THAT(errorOf(withReplaced("iterations: 2", "iterations: 0")),
              HasSubstr("s.yaml:12: estimator.iterations"));
  EXPECT_THAT(errorOf(withReplaced("iterations: 2", "iterations: 2.5")),
              HasSubstr("estimator.iterations: expected a whole number"));
  EXPECT_THAT(
      errorOf(withReplaced("wheel_gate_chi2: 10.83, ", "")),
      HasSubstr(
          "s.yaml:11: estimator.wheel_gate_chi2: missing (expected a number in [1, 1000000])"));
}

}  // namespace
}  // namespace walkex::model
