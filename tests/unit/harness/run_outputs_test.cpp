// `walkex run`'s output folder: a run killed by SIGTERM or SIGINT is still written and counted
// (run.json `interrupted`, log.csv to the last tick, exit 128 + signal); a reused --out holds
// exactly one run; an unwritable --out, or a folder that is not an earlier run's, fails before
// the simulation. Its memory does not grow with the run: log.csv is written as it goes and the
// scripted reference holds its motion, not the duration.
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "subprocess.hpp"

namespace walkex::harness {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("walkex_out_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int lines(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

TEST(RunOutputs, ATerminatedRunIsWrittenAndCountedAsInterrupted) {
  for (const int sig : {SIGTERM, SIGINT}) {
    const fs::path d = scratch("killed");
    test::Subprocess run(
        {WALKEX_CLI, "run", "stand_flat", "--set", "duration_s=600", "--out", (d / "run").string()},
        (d / "stdout.txt").string());
    ASSERT_TRUE(run.waitForOutput("stand_flat: 10 / ", 60.0)) << run.output();
    run.signal(sig);
    EXPECT_EQ(run.wait(30.0), 128 + sig) << run.output();
    std::ifstream in(d / "run" / "run.json");
    ASSERT_TRUE(in) << run.output();
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_TRUE(j.at("interrupted").get<bool>());
    EXPECT_EQ(j.at("signal"), sig == SIGTERM ? "SIGTERM" : "SIGINT");
    EXPECT_FALSE(j.at("passed").get<bool>());
    // The log holds every tick that ran: the header, then one row per 10 ms of the run.
    const double ran = j.at("duration_s").get<double>();
    EXPECT_GE(ran, 10.0);
    EXPECT_LT(ran, 600.0);
    EXPECT_NEAR(lines(d / "run" / "log.csv") - 1, ran * j.at("control_rate_hz").get<double>(), 1.5);
    EXPECT_THAT(run.output(), HasSubstr("interrupted by"));
    fs::remove_all(d);
  }
}

TEST(RunOutputs, ATerminatedPlanWritesItsIterateMarkedAndARunPlanningIsCountedAsInterrupted) {
  const fs::path d = scratch("plan_killed");
  test::Subprocess plan({WALKEX_CLI, "plan", "plan_step_turn30", "--out", (d / "plan").string()},
                        (d / "plan.txt").string());
  ASSERT_TRUE(plan.waitForOutput("walkex plan: iteration", 120.0)) << plan.output();
  plan.signal(SIGTERM);
  EXPECT_EQ(plan.wait(60.0), 128 + SIGTERM) << plan.output();
  std::ifstream in(d / "plan" / "plan.json");
  ASSERT_TRUE(in) << plan.output();
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j.at("interrupted").get<bool>());
  EXPECT_EQ(j.at("signal"), "SIGTERM");
  EXPECT_FALSE(j.at("converged").get<bool>());
  EXPECT_EQ(j.at("status"), "User_Requested_Stop");
  EXPECT_GT(lines(d / "plan" / "plan.csv"), 10);  // the iterate it had reached, sampled
  EXPECT_THAT(plan.output(), HasSubstr("interrupted by SIGTERM"));

  test::Subprocess run({WALKEX_CLI, "run", "plan_step_turn30", "--out", (d / "run").string()},
                       (d / "run.txt").string());
  ASSERT_TRUE(run.waitForOutput("planning: iteration", 120.0)) << run.output();
  run.signal(SIGINT);
  EXPECT_EQ(run.wait(60.0), 128 + SIGINT) << run.output();
  std::ifstream rin(d / "run" / "run.json");
  ASSERT_TRUE(rin) << run.output();
  const nlohmann::json r = nlohmann::json::parse(rin);
  EXPECT_TRUE(r.at("interrupted").get<bool>());
  EXPECT_EQ(r.at("signal"), "SIGINT");
  EXPECT_FALSE(r.at("passed").get<bool>());
  EXPECT_EQ(r.at("plan").at("status"), "User_Requested_Stop");
  fs::remove_all(d);
}

/// The process's resident memory, kB (/proc).
long residentKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

TEST(RunOutputs, ALongRunsMemoryDoesNotGrowWithItsDurationOrWhatItHasWritten) {
  // 100 000 s asked for: a reference sampled for all of it would be ≈ 8.5 GB before the first
  // tick, and a log kept in memory grows ≈ 0.36 MB per simulated second.
  const fs::path d = scratch("long");
  test::Subprocess run({WALKEX_CLI, "run", "stand_flat", "--set", "duration_s=100000", "--out",
                        (d / "run").string()},
                       (d / "stdout.txt").string());
  ASSERT_TRUE(run.waitForOutput("stand_flat: 30 / ", 120.0)) << run.output();
  const long early = residentKb(run.pid());
  ASSERT_TRUE(run.waitForOutput("stand_flat: 230 / ", 240.0)) << run.output();
  const long later = residentKb(run.pid());
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(30.0), 128 + SIGTERM) << run.output();
  RecordProperty("rss_30s_kb", std::to_string(early));
  RecordProperty("rss_230s_kb", std::to_string(later));
  ASSERT_GT(early, 0);
  EXPECT_LT(early, 200 * 1024);  // the model, the twin, the terrain: tens of MB
  EXPECT_LT(later - early, 4 * 1024) << early << " kB → " << later << " kB over 200 simulated s";
  // What ran was written, to its last tick.
  EXPECT_GE(lines(d / "run" / "log.csv"), 230 * 100);
  fs::remove_all(d);
}

TEST(RunOutputs, ACanLogIsStampedInEpochTimeSoLog2ascDatesItOnceAndToday) {
  const fs::path d = scratch("canlog");
  const long before = static_cast<long>(std::time(nullptr));
  test::Subprocess run({WALKEX_CLI, "run", "drive_over_bump", "--bus", "inproc", "--set",
                        "duration_s=1", "--out", (d / "run").string()},
                       (d / "stdout.txt").string());
  ASSERT_NE(run.wait(300.0), -1) << run.output();
  const long after = static_cast<long>(std::time(nullptr));
  std::ifstream in(d / "run" / "can.log");
  std::string first;
  ASSERT_TRUE(std::getline(in, first)) << run.output();
  const double stamp = std::stod(first.substr(1));  // "(1798171936.740417) can0 080#0000"
  EXPECT_GE(stamp, before - 1.0) << first;
  EXPECT_LE(stamp, after + 1.0) << first;
  const int frames = lines(d / "run" / "can.log");
  EXPECT_GT(frames, 100);  // a second of traffic at 100 Hz, several frames a tick
  if (!fs::exists("/usr/bin/log2asc")) {
    GTEST_SKIP() << "log2asc missing: scripts/install-deps installs can-utils";
  }
  const std::string asc =
      test::shellOutput("/usr/bin/log2asc -I " + (d / "run" / "can.log").string() +
                        " can0 can1 2>&1 | grep -c '^date'");
  EXPECT_EQ(std::stoi(asc), 1) << "log2asc's date banner, once for the whole log";
  char year[8];
  const std::time_t now = std::time(nullptr);
  std::strftime(year, sizeof year, "%Y", std::gmtime(&now));
  const std::string date = test::shellOutput(
      "/usr/bin/log2asc -I " + (d / "run" / "can.log").string() + " can0 can1 2>&1 | head -1");
  EXPECT_NE(date.find(year), std::string::npos) << date;
  fs::remove_all(d);
}

TEST(RunOutputs, AReusedOutHoldsOneRunAndAForeignOrUnwritableOneIsRefusedFirst) {
  const fs::path d = scratch("reuse");
  const fs::path out = d / "run";
  ASSERT_EQ(
      test::runCli("run stand_flat --set duration_s=1 --no-log --out " + out.string()).exit_code,
      0);
  std::ofstream(out / "can.log") << "(0.000000) can0 123#00\n";  // an earlier run's bus log
  const test::CliRun again =
      test::runCli("run stand_flat --set duration_s=1 --out " + out.string());
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_FALSE(fs::exists(out / "can.log"));
  EXPECT_TRUE(fs::exists(out / "log.csv"));
  for (const auto& e : fs::directory_iterator(d))  // no staging folder left beside it
    EXPECT_EQ(e.path().filename(), "run") << e.path();

  // A folder that is not an earlier run's is not replaced; a file in the way cannot be written.
  const fs::path foreign = d / "notes";
  fs::create_directories(foreign);
  std::ofstream(foreign / "thesis.tex") << "keep me\n";
  const test::CliRun refused = test::runCli("run stand_flat --out " + foreign.string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_THAT(refused.out, HasSubstr("holds files but no run.json"));
  EXPECT_TRUE(fs::exists(foreign / "thesis.tex"));
  std::ofstream(d / "file") << "x";
  // A 600 s run prints its progress every 10 s simulated: refused before the loop, none appears.
  const test::CliRun unwritable =
      test::runCli("run stand_flat --set duration_s=600 --out " + (d / "file" / "run").string());
  EXPECT_EQ(unwritable.exit_code, 1);
  EXPECT_THAT(unwritable.out, HasSubstr("--out:"));
  EXPECT_THAT(unwritable.out, ::testing::Not(HasSubstr("stand_flat: 10 / ")));
  fs::remove_all(d);
}

}  // namespace
}  // namespace walkex::harness
