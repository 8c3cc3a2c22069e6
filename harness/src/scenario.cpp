#include "walkex/harness/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "walkex/model/detail/yaml_read.hpp"
#include "walkex/model/errors.hpp"

namespace walkex::harness {
namespace {

namespace yaml = model::yaml;

}  // namespace

Scenario loadScenario(const std::string& path) {
  const YAML::Node root = yaml::loadDocument(yaml::readFileText(path), path);
  if (!root.IsMap()) model::throwModelError(path, 0, "document", "expected a map");
  yaml::onlyKeys(
      root, path, "",
      {"terrain", "seed", "duration_s", "control_rate_hz", "reference", "sensor_faults", "pass"});
  Scenario s;
  s.source = path;
  s.name = std::filesystem::path(path).stem().string();
  if (!root["terrain"] || !root["terrain"].IsScalar())
    model::throwModelError(path, yaml::lineOf(root), "terrain",
                           "expected the path of a terrain spec");
  const std::filesystem::path terrain(root["terrain"].Scalar());
  s.terrain_path =
      (terrain.is_absolute() ? terrain : std::filesystem::path(path).parent_path() / terrain)
          .lexically_normal()
          .string();
  if (root["seed"])
    s.seed = static_cast<std::uint64_t>(yaml::readNumberIn(root["seed"], path, "seed", 0, 1e15));
  s.duration_s = yaml::readNumberIn(root["duration_s"], path, "duration_s", 0.01, 1e5);
  if (root["control_rate_hz"])
    s.control_rate_hz =
        yaml::readNumberIn(root["control_rate_hz"], path, "control_rate_hz", 1, 1000);

  const YAML::Node ref = yaml::requireMap(root, "reference", path, "reference");
  if (!ref["type"] || !ref["type"].IsScalar())
    model::throwModelError(
        path, yaml::lineOf(ref), "reference.type",
        "expected stand, posture_sine, drive_straight, drive_arc, plan_drive or plan_step");
  const std::string type = ref["type"].Scalar();
  const auto num = [&](const char* key, double lo, double hi) {
    return yaml::readNumberIn(ref[key], path, std::string("reference.") + key, lo, hi);
  };
  constexpr double kDeg = M_PI / 180.0;
  if (type == "stand") {
    yaml::onlyKeys(ref, path, "reference", {"type"});
    s.motion = Scenario::Motion::kStand;
  } else if (type == "posture_sine") {
    yaml::onlyKeys(ref, path, "reference",
                   {"type", "height_amplitude_m", "roll_amplitude_deg", "pitch_amplitude_deg",
                    "frequency_hz"});
    s.motion = Scenario::Motion::kPostureSine;
    s.sine.height_amplitude = num("height_amplitude_m", 0, 0.5);
    s.sine.roll_amplitude = num("roll_amplitude_deg", 0, 15) * kDeg;
    s.sine.pitch_amplitude = num("pitch_amplitude_deg", 0, 15) * kDeg;
    s.sine.frequency = num("frequency_hz", 0.001, 2);
  } else if (type == "plan_drive") {
    // A planned drive: the goal in the start's base frame (forward, left, turn), planned on the
    // terrain's map by the whole-body planner (docs/plan.md).
    yaml::onlyKeys(ref, path, "reference",
                   {"type", "forward_m", "left_m", "turn_deg", "duration_s", "start_delay_s"});
    s.motion = Scenario::Motion::kPlanDrive;
    s.plan_drive.forward = num("forward_m", -100, 100);
    s.plan_drive.left = num("left_m", -100, 100);
    s.plan_drive.turn = num("turn_deg", -180, 180) * kDeg;
    s.plan_drive.duration = ref["duration_s"] ? num("duration_s", 0.1, 1e4) : 0.0;
    s.plan_drive.start_delay = ref["start_delay_s"] ? num("start_delay_s", 0, 1e4) : 1.0;
  } else if (type == "plan_step") {
    yaml::onlyKeys(
        ref, path, "reference",
        {"type", "forward_m", "left_m", "turn_deg", "cycles", "clearance_m", "start_delay_s"});
    s.motion = Scenario::Motion::kPlanStep;
    s.plan_step.forward = ref["forward_m"] ? num("forward_m", -5, 5) : 0.0;
    s.plan_step.left = ref["left_m"] ? num("left_m", -5, 5) : 0.0;
    s.plan_step.turn = ref["turn_deg"] ? num("turn_deg", -90, 90) * kDeg : 0.0;
    if (ref["cycles"]) {
      const double c = num("cycles", 1, 10);
      if (c != std::floor(c))
        model::throwModelError(path, yaml::lineOf(ref["cycles"]), "reference.cycles",
                               "expected a whole number");
      s.plan_step.cycles = static_cast<int>(c);
    }
    s.plan_step.clearance = ref["clearance_m"] ? num("clearance_m", 0.0, 1.0) : 0.15;
    s.plan_step.start_delay = ref["start_delay_s"] ? num("start_delay_s", 0, 1e4) : 1.0;
  } else if (type == "drive_straight" || type == "drive_arc") {
    const bool arc = type == "drive_arc";
    if (arc)
      yaml::onlyKeys(ref, path, "reference",
                     {"type", "speed_mps", "distance_m", "acceleration_mps2", "start_delay_s",
                      "curvature_per_m"});
    else
      yaml::onlyKeys(ref, path, "reference",
                     {"type", "speed_mps", "distance_m", "acceleration_mps2", "start_delay_s"});
    s.motion = Scenario::Motion::kDriveStraight;
    if (arc) {
      s.drive.curvature = num("curvature_per_m", -0.5, 0.5);
      if (s.drive.curvature == 0.0)
        model::throwModelError(path, yaml::lineOf(ref["curvature_per_m"]),
                               "reference.curvature_per_m",
                               "expected a nonzero curvature (use drive_straight for 0)");
    }
    s.drive.speed = num("speed_mps", -2.8, 2.8);
    s.drive.distance = num("distance_m", 0, 1000);
    s.drive.acceleration = num("acceleration_mps2", 0.01, 5);
    s.drive.start_delay = num("start_delay_s", 0, 1000);
  } else {
    model::throwModelError(
        path, yaml::lineOf(ref["type"]), "reference.type",
        "expected stand, posture_sine, drive_straight, drive_arc, plan_drive or plan_step, got '" +
            type + "'");
  }
  if (const YAML::Node f = root["sensor_faults"]) {
    if (!f.IsMap())
      model::throwModelError(path, yaml::lineOf(f), "sensor_faults",
                             "expected a map {gnss_outage, gnss_outlier}");
    yaml::onlyKeys(f, path, "sensor_faults", {"gnss_outage", "gnss_outlier"});
    if (const YAML::Node o = f["gnss_outage"]) {
      if (!o.IsMap())
        model::throwModelError(path, yaml::lineOf(o), "sensor_faults.gnss_outage",
                               "expected {start_s, duration_s}");
      yaml::onlyKeys(o, path, "sensor_faults.gnss_outage", {"start_s", "duration_s"});
      s.sensor_faults.gnss_outage_start_s =
          yaml::readNumberIn(o["start_s"], path, "sensor_faults.gnss_outage.start_s", 0, 1e6);
      s.sensor_faults.gnss_outage_duration_s =
          yaml::readNumberIn(o["duration_s"], path, "sensor_faults.gnss_outage.duration_s", 0, 1e6);
    }
    if (const YAML::Node o = f["gnss_outlier"]) {
      if (!o.IsMap())
        model::throwModelError(path, yaml::lineOf(o), "sensor_faults.gnss_outlier",
                               "expected {at_s, offset_m}");
      yaml::onlyKeys(o, path, "sensor_faults.gnss_outlier", {"at_s", "offset_m"});
      s.sensor_faults.gnss_outlier_at_s =
          yaml::readNumberIn(o["at_s"], path, "sensor_faults.gnss_outlier.at_s", 0, 1e6);
      s.sensor_faults.gnss_outlier_m =
          yaml::readNumberIn(o["offset_m"], path, "sensor_faults.gnss_outlier.offset_m", -1e3, 1e3);
    }
  }
  if (const YAML::Node pass = root["pass"]) {
    if (!pass.IsMap())
      model::throwModelError(path, yaml::lineOf(pass), "pass",
                             "expected a map of metric → largest passing value");
    for (const auto& kv : pass) {
      const std::string key = kv.first.as<std::string>();
      s.pass_max[key] = yaml::readNumber(kv.second, path, "pass." + key);
    }
  }
  return s;
}

interface::Reference scriptedReference(const model::Model& model, const Scenario& s,
                                       const Eigen::VectorXd& q0) {
  const double dt = 1.0 / s.control_rate_hz;
  switch (s.motion) {
    case Scenario::Motion::kStand:
      return control::standReference(model, q0, s.duration_s, dt);
    case Scenario::Motion::kPostureSine:
      return control::postureSineReference(model, q0, s.sine, s.duration_s, dt);
    case Scenario::Motion::kDriveStraight:
      return control::straightDriveReference(model, q0, s.drive, s.duration_s, dt);
    case Scenario::Motion::kPlanDrive:
    case Scenario::Motion::kPlanStep:
      break;
  }
  throw std::invalid_argument(
      s.source +
      ": a planned maneuver (plan_drive / plan_step) has no scripted reference: plan it first");
}

}  // namespace walkex::harness
