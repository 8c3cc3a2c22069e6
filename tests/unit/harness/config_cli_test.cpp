// `walkex config-keys` against the shipped files, and run.json's record of a run's configuration.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/common/sha256.hpp"
#include "walkex/model/load.hpp"
#include "walkex/model/sensor_config.hpp"

namespace walkex::harness {
namespace {

using test::runCli;
namespace fs = std::filesystem;

/// The listed key a file's key at `prefix` + `key` stands for: itself, or "<name>" where the
/// listed keys name entries by name (joints.<name>.mode); "" if none.
std::string listedAs(const std::set<std::string>& keys, const std::string& prefix,
                     const std::string& key) {
  for (const std::string& candidate : {prefix + key, prefix + "<name>"})
    for (const std::string& k : keys)
      if (k == candidate || k.rfind(candidate + ".", 0) == 0 || k.rfind(candidate + "[", 0) == 0)
        return candidate;
  return "";
}

/// Every key path of `n` under `prefix` that config-keys does not list.
void unlisted(const YAML::Node& n, const std::string& prefix, const std::set<std::string>& keys,
              std::vector<std::string>& missing) {
  if (n.IsSequence()) {
    for (const auto& item : n)
      unlisted(item, prefix.substr(0, prefix.size() - 1) + "[].", keys, missing);
    return;
  }
  if (!n.IsMap()) return;
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    if (key == "<<") continue;
    const std::string path = listedAs(keys, prefix, key);
    if (path.empty()) {
      missing.push_back(prefix + key);
      continue;
    }
    if (keys.count(path)) continue;  // a leaf (a number, a word, a list or map of them)
    unlisted(kv.second, path + ".", keys, missing);
  }
}

TEST(ConfigKeysCli, ListsEveryKeyOfEveryShippedFile) {
  const test::CliRun r = runCli("config-keys --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json all = nlohmann::json::parse(r.out);
  const fs::path assets(WALKEX_ASSETS_DIR);
  const std::vector<std::pair<std::string, std::vector<fs::path>>> kinds = {
      {"controller", {assets / "heap/controller.yaml"}},
      {"machine", {assets / "heap/machine.yaml"}},
      {"sensors", {assets / "heap/sensors.yaml"}},
      {"planner", {assets / "plan/planner.yaml"}}};
  std::vector<std::pair<std::string, std::vector<fs::path>>> globbed = kinds;
  for (const auto& [kind, dir] : {std::pair{"scenario", "scenarios"}, {"terrain", "terrain"}}) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(assets / dir))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    ASSERT_FALSE(files.empty()) << dir;
    globbed.emplace_back(kind, files);
  }
  for (const auto& [kind, files] : globbed) {
    ASSERT_TRUE(all.contains(kind)) << kind;
    std::set<std::string> keys;
    for (const auto& k : all.at(kind)) {
      keys.insert(k.at("key").get<std::string>());
      EXPECT_FALSE(k.at("type").get<std::string>().empty()) << k.dump();
    }
    for (const fs::path& f : files) {
      std::vector<std::string> missing;
      unlisted(YAML::LoadFile(f.string()), "", keys, missing);
      EXPECT_TRUE(missing.empty()) << f << ": " << ::testing::PrintToString(missing);
    }
  }
}

TEST(ConfigKeysCli, OneKindAsATableAndAnUnknownKindRefused) {
  const test::CliRun r = runCli("config-keys sensors");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("gnss.rate_hz"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("Hz"));
  EXPECT_THAT(r.out, ::testing::Not(::testing::HasSubstr("priorities.physics")));
  EXPECT_NE(runCli("config-keys sensor").exit_code, 0);
}

TEST(RunCli, RunJsonRecordsEveryInputFilesHashAndItsValuesAfterDefaults) {
  const fs::path dir =
      fs::temp_directory_path() / ("walkex_run_config_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path scenario = dir / "stand.yaml";
  std::ofstream(scenario) << "terrain: " << WALKEX_ASSETS_DIR
                          << "/terrain/flat_firm.yaml\nduration_s: 0.3\nreference: {type: stand}\n";
  const test::CliRun r = runCli("run " + scenario.string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream in(dir / "out" / "run.json");
  const nlohmann::json c = nlohmann::json::parse(in).at("configuration");
  for (const char* kind : {"scenario", "terrain", "machine", "urdf", "sensors", "controller"}) {
    ASSERT_TRUE(c.at("files").contains(kind)) << kind;
    const std::string path = c.at("files").at(kind).at("path");
    EXPECT_EQ(c.at("files").at(kind).at("sha256"), sha256Hex(config::readFileText(path))) << kind;
  }
  EXPECT_FALSE(c.at("files").contains("planner"));  // a scripted maneuver plans nothing
  const nlohmann::json& v = c.at("values");
  EXPECT_EQ(v.at("scenario").at("duration_s"), 0.3);
  EXPECT_EQ(v.at("scenario").at("control_rate_hz"), 100.0);  // the default, written out
  EXPECT_EQ(v.at("scenario").at("reference").at("type"), "stand");
  EXPECT_EQ(v.at("controller").at("priorities").at("physics"), 1);
  EXPECT_EQ(v.at("sensors").at("gnss").at("rate_hz"),
            model::loadSensorConfig(model::defaultSensorPath()).gnss.rate_hz);
  EXPECT_EQ(v.at("terrain").at("resolution"), 0.1);
  EXPECT_TRUE(v.at("machine").at("joints").contains("BOOM"));
  fs::remove_all(dir);
}

TEST(RunCli, ANamedScenarioRunsWithItsSeedAndKeysSetFromTheCommandLine) {
  const fs::path dir = fs::temp_directory_path() / ("walkex_run_set_" + std::to_string(getpid()));
  const test::CliRun r = runCli(
      "run stand_flat --seed 7 --set duration_s=0.3 --set terrain.resolution=0.2 "
      "--set controller.ik.gain=1.5 --out " +
      dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream in(dir / "run.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("seed"), 7);
  const nlohmann::json& v = j.at("configuration").at("values");
  EXPECT_EQ(v.at("scenario").at("seed"), 7);
  EXPECT_EQ(v.at("scenario").at("duration_s"), 0.3);
  EXPECT_EQ(v.at("terrain").at("resolution"), 0.2);
  EXPECT_EQ(v.at("controller").at("ik").at("gain"), 1.5);
  EXPECT_EQ(j.at("overrides").size(), 3u);
  // A bad value: one line naming it, nothing written.
  const fs::path bad = dir / "bad";
  const test::CliRun b = runCli("run stand_flat --set terrain.resolution=-1 --out " + bad.string());
  EXPECT_EQ(b.exit_code, 1);
  EXPECT_THAT(b.out, ::testing::HasSubstr("--set terrain.resolution=-1 (over "));
  EXPECT_EQ(std::count(b.out.begin(), b.out.end(), '\n'), 1) << b.out;
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_THAT(runCli("run no_such_scenario").out,
              ::testing::HasSubstr("'no_such_scenario' is neither a scenario file nor a name"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace walkex::harness
