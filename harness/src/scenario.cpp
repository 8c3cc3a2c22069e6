#include "walkex/harness/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness {
namespace {

constexpr double kDeg = M_PI / 180.0;

control::PostureSine postureSine(const ScenarioReference::PostureSine& p) {
  control::PostureSine c;
  c.height_amplitude = p.height_amplitude_m;
  c.roll_amplitude = p.roll_amplitude_deg * kDeg;
  c.pitch_amplitude = p.pitch_amplitude_deg * kDeg;
  c.frequency = p.frequency_hz;
  return c;
}

control::StraightDrive straightDrive(const ScenarioReference& r, double heading) {
  control::StraightDrive c;
  c.speed = r.drive.speed_mps;
  c.distance = r.drive.distance_m;
  c.acceleration = r.drive.acceleration_mps2;
  c.start_delay = r.drive.start_delay_s;
  c.curvature = r.type == ScenarioReference::Type::kDriveArc ? r.arc.curvature_per_m : 0.0;
  c.heading = heading;
  return c;
}

}  // namespace

Scenario loadScenario(const std::string& path, const std::vector<config::Override>& overrides) {
  return parseScenario(config::readFileText(path), path, overrides);
}

Scenario parseScenario(const std::string& text, const std::string& path,
                       const std::vector<config::Override>& overrides) {
  std::vector<config::Override> own, of_terrain;
  const std::string prefix = "terrain.";
  for (const config::Override& o : overrides)
    (o.path.rfind(prefix, 0) == 0 ? of_terrain : own).push_back(o);
  for (config::Override& o : of_terrain) o.path.erase(0, prefix.size());
  Scenario s = config::parseConfig<Scenario>(text, path, own);
  s.terrain_overrides = of_terrain;
  s.source = path;
  s.name = std::filesystem::path(path).stem().string();
  // Paths in a scenario are relative to its own folder, as a sweep's flattened samples need.
  const auto resolve = [&](const std::string& given) -> std::string {
    if (given.empty()) return "";
    const std::filesystem::path p(given);
    return (p.is_absolute() ? p : std::filesystem::path(path).parent_path() / p)
        .lexically_normal()
        .string();
  };
  s.terrain_path = resolve(s.terrain);
  s.controller_config_path = resolve(s.controller_config);
  s.planner_config_path = resolve(s.planner_config);
  s.twin.urdf_path = resolve(s.twin.urdf);
  s.twin.machine_path = resolve(s.twin.machine);
  return s;
}

std::string resolveScenario(const std::string& name, const std::string& option) {
  if (std::filesystem::exists(name)) return name;
  const std::string asset = model::assetPath("scenarios/" + name + ".yaml");
  if (std::filesystem::exists(asset)) return asset;
  throw std::invalid_argument(option + ": '" + name +
                              "' is neither a scenario file nor a name in " +
                              model::assetPath("scenarios") + " (e.g. drive_over_bump)");
}

interface::Reference scriptedReference(const model::Model& model, const Scenario& s,
                                       const Eigen::VectorXd& q0, double heading) {
  const double dt = 1.0 / s.control_rate_hz;
  using Type = ScenarioReference::Type;
  switch (s.reference.type) {
    case Type::kStand:
      return control::standReference(model, q0, s.duration_s, dt, heading);
    case Type::kPostureSine:
      return control::postureSineReference(model, q0, postureSine(s.reference.posture_sine),
                                           s.duration_s, dt, heading);
    case Type::kDriveStraight:
    case Type::kDriveArc: {
      const control::StraightDrive drive = straightDrive(s.reference, heading);
      // duration_s: auto: the reference ends where the drive stops; the run settles after it.
      return control::straightDriveReference(
          model, q0, drive, s.duration_auto ? control::straightDriveEndTime(drive) : s.duration_s,
          dt);
    }
    case Type::kPlanDrive:
    case Type::kPlanStep:
      break;
  }
  throw std::invalid_argument(
      s.source +
      ": a planned maneuver (plan_drive / plan_step) has no scripted reference: plan it first");
}

}  // namespace walkex::harness
