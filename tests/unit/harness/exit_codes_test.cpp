// docs/harness.md's table of exit codes, command by command: 0 success, 1 error, 2 usage, 3 the
// work ran and failed its checks.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli.hpp"

namespace walkex::harness {
namespace {

using test::runCli;
using ::testing::HasSubstr;

std::filesystem::path scratch(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("walkex_exit_" + name + "_" + std::to_string(::getpid()));
}

TEST(ExitCodes, UsageErrorsAreTwoAndHelpIsZero) {
  EXPECT_EQ(runCli("run").exit_code, 2);  // a required argument missing
  const test::CliRun unknown = runCli("run stand_flat --no-such-option");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.out, HasSubstr("--no-such-option"));
  EXPECT_EQ(runCli("run stand_flat --controller mpc").exit_code, 2);  // the option's own check
  EXPECT_EQ(runCli("no-such-command").exit_code, 2);
  // Values no option takes: NaN, ±inf, an empty string; a negative or empty seed.
  for (const char* bad : {"run stand_flat --bus-loss nan", "run stand_flat --bus-jitter inf",
                          "twin --terrain x.yaml --duration -inf", "run stand_flat --seed -1",
                          "terrain x.yaml --seed ''", "terrain x.yaml --seed 1e3",
                          "field --spin nan", "ecu-sim --watchdog inf", "ecu-sim --duration nan"}) {
    const test::CliRun r = runCli(bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.out;
    EXPECT_THAT(
        r.out, ::testing::AnyOf(HasSubstr("expected a finite number"), HasSubstr("expected a seed"),
                                HasSubstr("expected a value"), HasSubstr("not in range")))
        << bad;
  }
  EXPECT_EQ(runCli("run --help").exit_code, 0);
  EXPECT_EQ(runCli("--version").exit_code, 0);
  // A value the command itself refuses is an error, 1, not a usage error.
  EXPECT_EQ(
      runCli("twin --terrain /nonexistent/terrain.yaml --out " + scratch("x").string()).exit_code,
      1);
}

TEST(ExitCodes, AnErrorNamesItsPlaceTheScenarioLineKeyOrTheOption) {
  const auto d = scratch("names");
  std::filesystem::create_directories(d);
  const std::string flat = std::string(WALKEX_ASSETS_DIR) + "/terrain/flat_firm.yaml";
  struct Case {
    std::string scenario_body, expected;
  };
  // A file the scenario names: the scenario's file, line and key, whatever is wrong with it.
  for (const Case& c : std::vector<Case>{
           {"terrain: /nonexistent/t.yaml\n", "s.yaml:3: terrain: '/nonexistent/t.yaml'"},
           {"terrain: ''\n", "s.yaml:3: terrain: expected a file, got an empty path"},
           {"terrain: " + flat + "\ncontroller_config: .\n",
            "s.yaml:4: controller_config: '.' (" + d.string() + "/): is a folder"},
           {"terrain: " + flat + "\ntwin: {urdf: missing.urdf}\n",
            "s.yaml:4: twin.urdf: 'missing.urdf' (" + (d / "missing.urdf").string() +
                "): no such file"}}) {
    std::ofstream(d / "s.yaml") << "duration_s: 1\nreference: {type: stand}\n" << c.scenario_body;
    const test::CliRun r =
        runCli("run " + (d / "s.yaml").string() + " --out " + (d / "out").string());
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expected)) << c.scenario_body;
  }
  // A folder given as a log, and a scenario given to an option: the option and the path.
  const test::CliRun log = runCli("can-replay " + d.string());
  EXPECT_EQ(log.exit_code, 1) << log.out;
  EXPECT_THAT(log.out, HasSubstr("log: " + d.string() + ": is a folder"));
  const test::CliRun sim = runCli("ecu-sim --scenario /nonexistent/s.yaml --duration 1");
  EXPECT_EQ(sim.exit_code, 1) << sim.out;
  EXPECT_THAT(sim.out, HasSubstr("--scenario: '/nonexistent/s.yaml'"));
  const test::CliRun rep = runCli("rehearsal-report --field " + d.string() + " --sim " +
                                  d.string() + " --scenario no_such_scenario");
  EXPECT_EQ(rep.exit_code, 1) << rep.out;
  EXPECT_THAT(rep.out, HasSubstr("--scenario: 'no_such_scenario'"));
  std::filesystem::remove_all(d);
}

TEST(ExitCodes, CanLoadIsThreeAboveFiftyPercent) {
  const test::CliRun ok = runCli("can-load");
  EXPECT_EQ(ok.exit_code, 0) << ok.out;
  const test::CliRun loaded = runCli("can-load --rate 1000 --bitrate 125000");
  EXPECT_EQ(loaded.exit_code, 3) << loaded.out;
  EXPECT_THAT(loaded.out, HasSubstr("ABOVE 50 %"));
}

TEST(ExitCodes, TwinIsThreeWhenTheBodyHitsTheGroundAndRefusesAnEndlessDuration) {
  const std::string terrains = std::string(WALKEX_ASSETS_DIR) + "/terrain/";
  const auto out = scratch("twin");
  const test::CliRun stands =
      runCli("twin --terrain " + terrains + "flat_firm.yaml --duration 2 --out " + out.string());
  EXPECT_EQ(stands.exit_code, 0) << stands.out;
  // hills_bumps at seed 3: the joint hold tips the body onto the ground (seeds 0–2 stand).
  const test::CliRun crashes =
      runCli("twin --terrain " + terrains + "hills_bumps.yaml --seed 3 --duration 5 --out " +
             out.string());
  EXPECT_EQ(crashes.exit_code, 3) << crashes.out;
  EXPECT_THAT(crashes.out, HasSubstr("CRASHED"));
  for (const char* d : {"inf", "nan", "0", "1e9"}) {
    const test::CliRun r = runCli("twin --terrain " + terrains + "flat_firm.yaml --duration " + d +
                                  " --out " + out.string());
    EXPECT_NE(r.exit_code, 0) << d;
    EXPECT_THAT(r.out, HasSubstr("--duration")) << d;
  }
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace walkex::harness
