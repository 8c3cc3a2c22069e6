#include "walkex/harness/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness {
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

}  // namespace walkex::harness
