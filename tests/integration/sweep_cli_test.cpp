// `walkex sweep` end to end on the shipped smoke sweep: results a real JUnit reader accepts,
// samples `walkex run` reproduces bit for bit (from their flattened files, and from the base
// scenario with the values as --set), shards that merge into the unsharded result, --resume,
// a clean stop on SIGTERM, bad input refused before anything is written, and compare's verdicts.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "walkex/harness/sweep/results.hpp"

namespace walkex {
namespace {
namespace fs = std::filesystem;

const std::string kSmoke = std::string(WALKEX_ASSETS_DIR) + "/sweeps/smoke.yaml";

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

fs::path tempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("walkex_sweep_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

/// A record without what differs between two runs of the same sample: wall times, paths, and
/// the metrics that time this host.
nlohmann::json comparable(nlohmann::json r) {
  for (const char* k : {"wall_s", "work_s", "settle_s", "run_dir", "replay"}) r.erase(k);
  for (auto it = r["metrics"].begin(); it != r["metrics"].end();)
    it = harness::sweep::isTimingMetric(it.key()) ? r["metrics"].erase(it) : std::next(it);
  return r;
}

/// The smoke sweep, run once for the tests that read its results.
class SmokeSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = tempDir("smoke");
    run_ = test::runCli("sweep " + kSmoke + " -j 2 --out " + out_.string() + " --progress lines");
  }
  static fs::path out_;
  static test::CliRun run_;
};
fs::path SmokeSweep::out_;
test::CliRun SmokeSweep::run_;

TEST_F(SmokeSweep, WritesEveryResultFile) {
  ASSERT_EQ(run_.exit_code, 0) << run_.out;
  const nlohmann::json s = readJson(out_ / "sweep.json");
  ASSERT_EQ(s["samples"].size(), 8u);
  EXPECT_EQ(s["finished"], 8);
  EXPECT_EQ(s["provenance"]["walkex_version"].get<std::string>().empty(), false);
  EXPECT_TRUE(s["provenance"]["inputs_sha256"].contains(kSmoke));
  std::int64_t passed = 0;
  for (const auto& r : s["samples"]) {
    passed += r["passed"].get<bool>();
    EXPECT_TRUE(r["status"] == "passed" || r["status"] == "failed") << r.dump();
    EXPECT_TRUE(fs::exists(out_ / "runs" / std::to_string(r["index"].get<int>()) / "run.json"));
  }
  EXPECT_EQ(s["pass"]["passed"], passed);
  const double lo = s["pass"]["wilson95"][0], hi = s["pass"]["wilson95"][1];
  EXPECT_LE(lo, s["pass"]["rate"].get<double>());
  EXPECT_GE(hi, s["pass"]["rate"].get<double>());
  EXPECT_EQ(s["by_value"]["controller"]["wbc"]["n"], 4);
  // rows.csv: a header and a row per sample.
  std::ifstream csv(out_ / "rows.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 9);
  EXPECT_NE(run_.out.find("(Wilson 95 %)"), std::string::npos);
  EXPECT_NE(run_.out.find("walkex run " + (out_ / "runs").string()), std::string::npos) << run_.out;
}

TEST_F(SmokeSweep, JunitReadBackByJunitparser) {
  ASSERT_EQ(run_.exit_code, 0) << run_.out;
  if (std::system("/usr/bin/python3 -c 'import junitparser' 2>/dev/null") != 0)
    GTEST_SKIP() << "python3-junitparser not installed (scripts/install-deps installs it)";
  const nlohmann::json s = readJson(out_ / "sweep.json");
  std::int64_t failed = 0;
  for (const auto& r : s["samples"]) failed += r["status"] == "failed";
  const std::string py =
      "import junitparser,sys\n"
      "x=junitparser.JUnitXml.fromfile(sys.argv[1])\n"
      "cases=[c for suite in x for c in suite]\n"
      "fails=[c for c in cases if c.result and isinstance(c.result[0], junitparser.Failure)]\n"
      "print(len(cases), len(fails), cases[0].name)\n";
  std::ofstream(out_ / "read_junit.py") << py;
  FILE* p = popen(("/usr/bin/python3 " + (out_ / "read_junit.py").string() + " " +
                   (out_ / "junit.xml").string())
                      .c_str(),
                  "r");
  char buf[512] = {};
  const std::size_t n = fread(buf, 1, sizeof buf - 1, p);
  EXPECT_EQ(pclose(p), 0);
  const std::string got(buf, n);
  EXPECT_EQ(got.rfind("8 " + std::to_string(failed) + " sample 0: ", 0), 0u) << got;
}

TEST_F(SmokeSweep, SamplesReplayBitForBit) {
  ASSERT_EQ(run_.exit_code, 0) << run_.out;
  const nlohmann::json s = readJson(out_ / "sweep.json");
  const nlohmann::json& r = s["samples"][3];
  const fs::path dir = out_ / "runs" / "3";
  const nlohmann::json original = readJson(dir / "run.json");
  // From the flattened files.
  const fs::path again = tempDir("replay");
  const test::CliRun replay =
      test::runCli("run " + (dir / "scenario.yaml").string() + " --out " + again.string());
  ASSERT_TRUE(replay.exit_code == 0 || replay.exit_code == 3) << replay.out;
  EXPECT_EQ(comparable({{"metrics", readJson(again / "run.json")["metrics"]}}),
            comparable({{"metrics", original["metrics"]}}));
  // From the base scenario with the sample's values given on the command line.
  std::string set;
  for (const auto& [k, v] : r["parameters"].items())
    set += k == "controller"
               ? " --controller " + v.get<std::string>()
               : " --set " + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  const fs::path by_set = tempDir("byset");
  const test::CliRun direct =
      test::runCli("run drive_over_bump --seed " + std::to_string(r["seed"].get<std::uint64_t>()) +
                   set + " --no-log --out " + by_set.string());
  ASSERT_TRUE(direct.exit_code == 0 || direct.exit_code == 3) << direct.out;
  EXPECT_EQ(comparable({{"metrics", readJson(by_set / "run.json")["metrics"]}}),
            comparable({{"metrics", original["metrics"]}}));
  fs::remove_all(again);
  fs::remove_all(by_set);
}

TEST_F(SmokeSweep, ShardsMergeIntoTheUnshardedResult) {
  ASSERT_EQ(run_.exit_code, 0) << run_.out;
  const fs::path a = tempDir("shard0"), b = tempDir("shard1"), m = tempDir("merged");
  ASSERT_EQ(
      test::runCli("sweep " + kSmoke + " -j 2 --shard 0/2 --progress none --out " + a.string())
          .exit_code,
      0);
  ASSERT_EQ(
      test::runCli("sweep " + kSmoke + " -j 2 --shard 1/2 --progress none --out " + b.string())
          .exit_code,
      0);
  EXPECT_EQ(readJson(a / "sweep.json")["samples"].size(), 4u);
  const test::CliRun merge =
      test::runCli("sweep merge " + a.string() + " " + b.string() + " --out " + m.string());
  ASSERT_EQ(merge.exit_code, 0) << merge.out;
  const nlohmann::json one = readJson(out_ / "sweep.json"), merged = readJson(m / "sweep.json");
  ASSERT_EQ(merged["samples"].size(), one["samples"].size());
  for (std::size_t k = 0; k < one["samples"].size(); ++k)
    EXPECT_EQ(comparable(merged["samples"][k]), comparable(one["samples"][k])) << k;
  for (const char* key : {"pass", "by_value", "by_family", "status_counts"})
    EXPECT_EQ(merged[key], one[key]) << key;
  // One shard alone is not the sweep: merge says what is missing.
  const test::CliRun half = test::runCli("sweep merge " + a.string() + " --out " + m.string());
  EXPECT_EQ(half.exit_code, 3) << half.out;
  // Comparing the sweep with itself: no regression. Against a sweep where every sample failed
  // (the same records, passed turned false): a regression, exit 1.
  const test::CliRun same = test::runCli("sweep compare " + out_.string() + " " + m.string() +
                                         " --out " + (m / "c.json").string());
  EXPECT_EQ(same.exit_code, 0) << same.out;
  nlohmann::json worse = merged;
  for (std::size_t k = 0; k < 3; ++k) worse["samples"] += worse["samples"][k];
  for (auto& r : worse["samples"]) r["passed"] = false;
  nlohmann::json better = merged;
  for (auto& r : better["samples"]) r["passed"] = true;
  for (std::size_t k = 0; k < 3; ++k) better["samples"] += better["samples"][k];
  std::ofstream(m / "worse.json") << worse.dump();
  std::ofstream(m / "better.json") << better.dump();
  const test::CliRun regression =
      test::runCli("sweep compare " + (m / "better.json").string() + " " +
                   (m / "worse.json").string() + " --out " + (m / "c.json").string());
  EXPECT_EQ(regression.exit_code, 3) << regression.out;
  EXPECT_TRUE(readJson(m / "c.json")["regressed"].get<bool>());
  for (const auto& d : {a, b, m}) fs::remove_all(d);
}

TEST_F(SmokeSweep, ResumeRunsOnlyWhatDidNotFinish) {
  ASSERT_EQ(run_.exit_code, 0) << run_.out;
  const fs::path r = tempDir("resume");
  fs::copy(out_, r, fs::copy_options::recursive);
  fs::remove(r / "runs" / "2" / "sample.json");
  fs::remove(r / "runs" / "5" / "sample.json");
  const test::CliRun again =
      test::runCli("sweep " + kSmoke + " -j 2 --progress lines --resume --out " + r.string());
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_NE(again.out.find("6 of 8 samples finished before; running 2"), std::string::npos)
      << again.out;
  const nlohmann::json one = readJson(out_ / "sweep.json"), resumed = readJson(r / "sweep.json");
  ASSERT_EQ(resumed["samples"].size(), 8u);
  for (std::size_t k = 0; k < 8; ++k)
    EXPECT_EQ(comparable(resumed["samples"][k]), comparable(one["samples"][k])) << k;
  // Without --resume, a folder holding a sweep is not overwritten.
  const test::CliRun refused = test::runCli("sweep " + kSmoke + " --out " + r.string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.out.find("holds a sweep already"), std::string::npos) << refused.out;
  fs::remove_all(r);
}

TEST(SweepCli, BadInputRefusedBeforeAnythingIsWritten) {
  const fs::path d = tempDir("bad");
  fs::create_directories(d);
  const auto refused = [&](const std::string& body, const std::string& expect) {
    std::ofstream(d / "bad.yaml") << "scenario: drive_over_bump\n" << body;
    const fs::path out = d / "out";
    const test::CliRun r =
        test::runCli("sweep " + (d / "bad.yaml").string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 1) << body;
    EXPECT_NE(r.out.find(expect), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out)) << body;
  };
  refused("samples: 0\n", "bad.yaml:2: samples:");
  refused("samples: 2\nvary:\n  reference.speeed_mps: !Uniform {min: 0.2, max: 0.8}\n",
          "bad.yaml:4: vary.reference.speeed_mps:");
  refused("samples: 2\nvary:\n  reference.speed_mps: !Uniform {min: 0.8, max: 0.2}\n",
          "bad.yaml:4: vary.reference.speed_mps: expected min ≤ max");
  refused("samples: 2\nvary:\n  reference.speed_mps: !Gaussian {mean: 0.5, stddev: -0.1}\n",
          "bad.yaml:4: vary.reference.speed_mps.stddev:");
  std::ofstream(d / "ok.yaml") << "scenario: drive_over_bump\nsamples: 2\n";
  const test::CliRun shard = test::runCli("sweep " + (d / "ok.yaml").string() +
                                          " --shard 3/2 --out " + (d / "out").string());
  EXPECT_EQ(shard.exit_code, 1);
  EXPECT_NE(shard.out.find("--shard: expected K/N with 0 ≤ K < N"), std::string::npos) << shard.out;
  EXPECT_FALSE(fs::exists(d / "out"));
  std::ofstream(d / "file") << "x";
  const test::CliRun unwritable =
      test::runCli("sweep " + (d / "ok.yaml").string() + " --out " + (d / "file" / "out").string());
  EXPECT_EQ(unwritable.exit_code, 1);
  EXPECT_NE(unwritable.out.find("--out:"), std::string::npos) << unwritable.out;
  fs::remove_all(d);
}

TEST(SweepCli, SigtermStopsCleanlyAndKeepsWhatFinished) {
  const fs::path d = tempDir("sigterm");
  fs::create_directories(d);
  std::ofstream(d / "long.yaml") << "scenario: drive_over_bump\nsamples: 40\nvary:\n"
                                    "  reference.speed_mps: !Uniform {min: 0.3, max: 0.6}\n";
  const std::string cmd = std::string(WALKEX_CLI) + " sweep " + (d / "long.yaml").string() +
                          " -j 2 --progress lines --out " + (d / "out").string() + " > " +
                          (d / "log").string() + " 2>&1";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), nullptr);
    _exit(127);
  }
  // Until a few samples finished.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  const auto finished = [&] {
    int n = 0;
    if (fs::exists(d / "out" / "runs"))
      for (const auto& e : fs::directory_iterator(d / "out" / "runs"))
        n += fs::exists(e.path() / "sample.json");
    return n;
  };
  while (finished() < 3 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const nlohmann::json s = readJson(d / "out" / "sweep.json");
  EXPECT_EQ(s["interrupted_by"], "SIGTERM");
  EXPECT_GE(s["samples"].size(), 3u);
  EXPECT_LT(s["samples"].size(), 40u);
  // No run is left behind: the runs are forked from the sweep, so a survivor would still carry
  // its command line. ("[s]weep": the pattern does not match the shell that runs pgrep.)
  const std::string alive = "pgrep -f '[s]weep " + (d / "long.yaml").string() + "' > /dev/null";
  EXPECT_NE(std::system(alive.c_str()), 0);
  fs::remove_all(d);
}

}  // namespace
}  // namespace walkex
