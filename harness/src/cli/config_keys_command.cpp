// `walkex config-keys [KIND]`: the keys each configuration file takes, with unit, range, default
// and meaning, walked from the same field lists the readers use (common/config/key_list.hpp).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "walkex/common/config/key_list.hpp"
#include "walkex/control/controller_config.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/model/machine_config.hpp"
#include "walkex/model/sensor_config.hpp"
#include "walkex/plan/planner_config.hpp"
#include "walkex/terrain/terrain_spec.hpp"

namespace walkex::harness::cli {
namespace {

struct FileKind {
  const char* name;
  const char* files;  ///< where such files live
  std::vector<config::KeyInfo> (*keys)();
};

const std::vector<FileKind>& fileKinds() {
  static const std::vector<FileKind> kinds = {
      {"scenario", "assets/scenarios/*.yaml", &config::listKeys<Scenario>},
      {"terrain", "assets/terrain/*.yaml", &config::listKeys<terrain::TerrainSpec>},
      {"controller", "assets/heap/controller.yaml", &config::listKeys<control::ControllerConfig>},
      {"planner", "assets/plan/planner.yaml", &config::listKeys<plan::PlannerConfig>},
      {"machine", "assets/heap/machine.yaml", &config::listKeys<model::MachineConfig>},
      {"sensors", "assets/heap/sensors.yaml", &config::listKeys<model::SensorConfig>}};
  return kinds;
}

nlohmann::json keysJson(const std::vector<config::KeyInfo>& keys) {
  nlohmann::json a = nlohmann::json::array();
  for (const config::KeyInfo& k : keys)
    a.push_back({{"key", k.path},
                 {"type", k.type},
                 {"unit", k.unit},
                 {"range", k.range},
                 {"required", k.required},
                 {"default", k.default_value},
                 {"meaning", k.doc}});
  return a;
}

int printKeys(const std::string& kind, bool json) {
  nlohmann::json all = nlohmann::json::object();
  for (const FileKind& f : fileKinds()) {
    if (!kind.empty() && kind != f.name) continue;
    const std::vector<config::KeyInfo> keys = f.keys();
    if (json) {
      all[f.name] = keysJson(keys);
      continue;
    }
    std::cout << "# " << f.name << " (" << f.files << ")\n" << config::formatKeyTable(keys);
    if (kind.empty()) std::cout << "\n";
  }
  if (json) std::cout << all.dump(2) << "\n";
  return 0;
}

}  // namespace

Subcommand addConfigKeys(CLI::App& app) {
  struct Options {
    std::string kind;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "config-keys",
      "Print the keys a configuration file takes: key path, type, unit, range, default (or "
      "'(required)') and meaning, from the same field lists the readers use. A file with a key "
      "not listed here, or a value outside its range, is refused naming the file, line and key.");
  std::vector<std::string> names;
  for (const FileKind& f : fileKinds()) names.push_back(f.name);
  sub->add_option("kind", o->kind, "one kind of file (default: all)")->check(CLI::IsMember(names));
  sub->add_flag("--json", o->json, "print JSON instead of tables");
  return {sub, [o] { return printKeys(o->kind, o->json); }};
}

}  // namespace walkex::harness::cli
