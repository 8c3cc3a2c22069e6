#include "walkex/model/sensor_config.hpp"

#include <cmath>

#include "walkex/model/detail/yaml_read.hpp"
#include "walkex/model/load.hpp"

namespace walkex::model {
namespace {

using yaml::lineOf;

ImuConfig readImu(const YAML::Node& n, const std::string& src, const std::string& el) {
  yaml::onlyKeys(n, src, el,
                 {"gyro_noise", "accelerometer_noise", "gyro_bias", "accelerometer_bias"});
  ImuConfig c;
  c.gyro_noise = yaml::readNumberIn(n["gyro_noise"], src, el + ".gyro_noise", 0.0, 1.0);
  c.accelerometer_noise =
      yaml::readNumberIn(n["accelerometer_noise"], src, el + ".accelerometer_noise", 0.0, 10.0);
  c.gyro_bias = yaml::readNumberIn(n["gyro_bias"], src, el + ".gyro_bias", 0.0, 1.0);
  c.accelerometer_bias =
      yaml::readNumberIn(n["accelerometer_bias"], src, el + ".accelerometer_bias", 0.0, 10.0);
  return c;
}

}  // namespace

SensorConfig parseSensorConfig(const std::string& text, const std::string& src) {
  const YAML::Node root = yaml::loadDocument(text, src);
  if (!root.IsMap())
    throwModelError(src, 0, "document", "expected a map with joints, imus, gnss, estimator");
  yaml::onlyKeys(root, src, "", {"joints", "imus", "gnss", "estimator"});
  SensorConfig c;
  c.source = src;

  const YAML::Node j = yaml::requireMap(root, "joints", src, "joints");
  yaml::onlyKeys(j, src, "joints",
                 {"latency_s", "encoder_noise", "encoder_velocity_noise", "effort_noise"});
  c.joint_latency_s = yaml::readNumberIn(j["latency_s"], src, "joints.latency_s", 0.0, 1.0);
  c.encoder_noise = yaml::readNumberIn(j["encoder_noise"], src, "joints.encoder_noise", 0.0, 1.0);
  c.encoder_velocity_noise = yaml::readNumberIn(j["encoder_velocity_noise"], src,
                                                "joints.encoder_velocity_noise", 0.0, 10.0);
  c.effort_noise = yaml::readNumberIn(j["effort_noise"], src, "joints.effort_noise", 0.0, 1.0);

  const YAML::Node imus = yaml::requireMap(root, "imus", src, "imus");
  yaml::onlyKeys(imus, src, "imus", {"averaging_window_s", "chassis", "cabin"});
  c.imu_averaging_window_s =
      yaml::readNumberIn(imus["averaging_window_s"], src, "imus.averaging_window_s", 1e-4, 1.0);
  c.chassis_imu =
      readImu(yaml::requireMap(imus, "chassis", src, "imus.chassis"), src, "imus.chassis");
  c.cabin_imu = readImu(yaml::requireMap(imus, "cabin", src, "imus.cabin"), src, "imus.cabin");

  const YAML::Node g = yaml::requireMap(root, "gnss", src, "gnss");
  yaml::onlyKeys(g, src, "gnss", {"rate_hz", "noise_m", "antennas"});
  c.gnss_rate_hz = yaml::readNumberIn(g["rate_hz"], src, "gnss.rate_hz", 0.1, 100.0);
  c.gnss_noise = yaml::readNumberIn(g["noise_m"], src, "gnss.noise_m", 0.0, 10.0);
  const YAML::Node ants = g["antennas"];
  if (!ants || !ants.IsSequence() || ants.size() < 1 || ants.size() > 2)
    throwModelError(src, lineOf(ants ? ants : g), "gnss.antennas",
                    "expected a list of one or two antennas");
  for (size_t i = 0; i < ants.size(); ++i) {
    const std::string el = "gnss.antennas[" + std::to_string(i) + "]";
    const YAML::Node a = ants[i];
    if (!a.IsMap()) throwModelError(src, lineOf(a), el, "expected a map {frame, position}");
    yaml::onlyKeys(a, src, el, {"frame", "position"});
    GnssAntenna ant;
    if (!a["frame"] || !a["frame"].IsScalar())
      throwModelError(src, lineOf(a), el + ".frame", "expected a frame name");
    ant.frame = a["frame"].Scalar();
    const YAML::Node p = a["position"];
    if (!p || !p.IsSequence() || p.size() != 3)
      throwModelError(src, lineOf(p ? p : a), el + ".position", "expected [x, y, z] in metres");
    for (int k = 0; k < 3; ++k)
      ant.position[k] = yaml::readNumberIn(p[k], src, el + ".position", -20.0, 20.0);
    c.antennas.push_back(ant);
  }

  const YAML::Node e = yaml::requireMap(root, "estimator", src, "estimator");
  yaml::onlyKeys(e, src, "estimator",
                 {"gyro_bias_walk", "accelerometer_bias_walk", "wheel_lateral_velocity_noise",
                  "wheel_normal_velocity_noise", "gnss_gate_chi2", "wheel_gate_chi2",
                  "gnss_lockout_s", "iterations", "alignment_s"});
  EstimatorConfig& ec = c.estimator;
  ec.gyro_bias_walk =
      yaml::readNumberIn(e["gyro_bias_walk"], src, "estimator.gyro_bias_walk", 0.0, 1.0);
  ec.accelerometer_bias_walk = yaml::readNumberIn(e["accelerometer_bias_walk"], src,
                                                  "estimator.accelerometer_bias_walk", 0.0, 1.0);
  ec.wheel_lateral_velocity = yaml::readNumberIn(
      e["wheel_lateral_velocity_noise"], src, "estimator.wheel_lateral_velocity_noise", 1e-4, 10.0);
  ec.wheel_normal_velocity = yaml::readNumberIn(
      e["wheel_normal_velocity_noise"], src, "estimator.wheel_normal_velocity_noise", 1e-4, 10.0);
  ec.gnss_gate_chi2 =
      yaml::readNumberIn(e["gnss_gate_chi2"], src, "estimator.gnss_gate_chi2", 1.0, 1e6);
  ec.wheel_gate_chi2 =
      yaml::readNumberIn(e["wheel_gate_chi2"], src, "estimator.wheel_gate_chi2", 1.0, 1e6);
  if (e["gnss_lockout_s"])
    ec.gnss_lockout_s =
        yaml::readNumberIn(e["gnss_lockout_s"], src, "estimator.gnss_lockout_s", 0.0, 1e4);
  const double iterations =
      yaml::readNumberIn(e["iterations"], src, "estimator.iterations", 1.0, 10.0);
  if (iterations != std::floor(iterations))
    throwModelError(src, lineOf(e["iterations"]), "estimator.iterations",
                    "expected a whole number");
  ec.iterations = static_cast<int>(iterations);
  ec.alignment_s = yaml::readNumberIn(e["alignment_s"], src, "estimator.alignment_s", 0.0, 60.0);
  return c;
}

SensorConfig loadSensorConfig(const std::string& path) {
  return parseSensorConfig(yaml::readFileText(path), path);
}

std::string defaultSensorPath() { return assetPath("heap/sensors.yaml"); }

}  // namespace walkex::model
