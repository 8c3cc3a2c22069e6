#include "walkex/harness/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness {
namespace {

/// The line where `key` ("terrain", "twin.urdf") is set in the file; 0 where it is not (an
/// override set it).
int lineOfKey(const YAML::Node& root, const std::string& key) {
  YAML::Node n = root;
  for (size_t from = 0; from <= key.size();) {
    const size_t dot = std::min(key.find('.', from), key.size());
    if (!n.IsMap()) return 0;
    n = n[key.substr(from, dot - from)];
    from = dot + 1;
  }
  return config::lineOf(n);
}

void checkNamedFile(const YAML::Node& root, const std::string& scenario, const std::string& key,
                    const std::string& given, const std::string& resolved, bool required = false) {
  const auto fail = [&](const std::string& what) {
    throw ConfigError(scenario, lineOfKey(root, key), key, what);
  };
  if (given.empty()) {
    if (required) fail("expected a file, got an empty path");
    return;
  }
  std::error_code ec;
  if (!std::filesystem::exists(resolved, ec))
    fail("'" + given + "' (" + resolved + "): no such file");
  if (const std::string why = config::notAFile(resolved); !why.empty())
    fail("'" + given + "' (" + resolved + "): " + why);
}

}  // namespace

Scenario loadScenario(const std::string& path, const std::vector<config::Override>& overrides) {
  const std::string text = config::readFileText(path);
  Scenario s = parseScenario(text, path, overrides);
  // A file the scenario names is refused here, naming the scenario's line and key, not later
  // by the reader of that file naming only itself (or nothing, for an empty path). The text is
  // loaded once more for the keys' lines: a small file, at load only.
  const YAML::Node root = YAML::Load(text);
  checkNamedFile(root, path, "terrain", s.terrain, s.terrain_path, true);
  checkNamedFile(root, path, "controller_config", s.controller_config, s.controller_config_path);
  checkNamedFile(root, path, "planner_config", s.planner_config, s.planner_config_path);
  checkNamedFile(root, path, "twin.urdf", s.twin.urdf, s.twin.urdf_path);
  checkNamedFile(root, path, "twin.machine", s.twin.machine, s.twin.machine_path);
  return s;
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
  std::error_code ec;  // a name the system refuses (too long, …) is neither: not a throw
  if (std::filesystem::exists(name, ec)) return name;
  const std::string asset = model::assetPath("scenarios/" + name + ".yaml");
  if (std::filesystem::exists(asset, ec)) return asset;
  throw std::invalid_argument(option + ": '" + name +
                              "' is neither a scenario file nor a name in " +
                              model::assetPath("scenarios") + " (e.g. drive_over_bump)");
}

}  // namespace walkex::harness
