// The sweep's parts without a run: the file reader's refusals, the samples' draws (a pure
// function of seed and index), the flattening, the process pool's ends, and the statistics
// against closed-form values.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "walkex/common/config/field.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/sweep/compare.hpp"
#include "walkex/harness/sweep/process_pool.hpp"
#include "walkex/harness/sweep/results.hpp"
#include "walkex/harness/sweep/sample.hpp"
#include "walkex/harness/sweep/sweep_spec.hpp"
#include "walkex/terrain/terrain_spec.hpp"

namespace walkex::harness::sweep {
namespace {

const std::string kScenario = std::string(WALKEX_ASSETS_DIR) + "/scenarios/drive_over_bump.yaml";

SweepSpec spec(const std::string& body, const std::string& source = "test_sweep.yaml") {
  return parseSweepSpec("scenario: " + kScenario + "\n" + body, source);
}

/// The message of the ConfigError `body` raises (and that it raises one).
std::string refusal(const std::string& body) {
  try {
    const SweepSpec s = spec(body);
    sweepSamples(s, Shard{});
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << body;
  return "";
}

TEST(SweepSpec, RefusesBadInputWithFileLineAndField) {
  EXPECT_EQ(refusal("samples: 0\n").rfind("test_sweep.yaml:2: samples: expected a whole number", 0),
            0u);
  EXPECT_NE(refusal("samples: 2\nvary:\n  reference.speed_mps: !Uniform {min: 0.8, max: 0.2}\n")
                .find("test_sweep.yaml:4: vary.reference.speed_mps: expected min ≤ max"),
            std::string::npos);
  EXPECT_NE(refusal("samples: 2\nvary:\n  reference.speed_mps: !Gaussian {mean: 0.5, stddev: -1}\n")
                .find("test_sweep.yaml:4: vary.reference.speed_mps.stddev: expected a standard "
                      "deviation ≥ 0"),
            std::string::npos);
  EXPECT_NE(refusal("samples: 2\nvary:\n  reference.speed_mps: !Uniform {min: 0, max: .inf}\n")
                .find("expected a finite number"),
            std::string::npos);
  // An unknown key is found on the sample it would be applied to: the line of the parameter.
  const std::string unknown =
      refusal("samples: 2\nvary:\n  reference.sped_mps: !Uniform {min: 0.2, max: 0.8}\n");
  EXPECT_EQ(unknown.rfind("test_sweep.yaml:4: vary.reference.sped_mps: sample 0", 0), 0u)
      << unknown;
  EXPECT_NE(unknown.find("unknown key"), std::string::npos) << unknown;
  const std::string out_of_range =
      refusal("samples: 2\nvary:\n  terrain.resolution: !Uniform {min: -1, max: -0.5}\n");
  EXPECT_EQ(out_of_range.rfind("test_sweep.yaml:4: vary.terrain.resolution", 0), 0u)
      << out_of_range;
  // 10⁹ grid points.
  std::string grid = "samples: 1\ngrid:\n";
  for (int k = 0; k < 9; ++k) {
    grid += "  terrain.features[0].position[" + std::to_string(k % 2) + "x" + std::to_string(k) +
            "]: [";
    for (int v = 0; v < 10; ++v) grid += (v ? ", " : "") + std::to_string(v);
    grid += "]\n";
  }
  EXPECT_NE(refusal(grid).find("more than 1000000 runs"), std::string::npos);
  EXPECT_NE(refusal("samples: 2\nsmaples: 3\n").find("test_sweep.yaml:3: smaples: unknown key"),
            std::string::npos);
  EXPECT_NE(refusal("samples: 2\nvary:\n  seed: 3\n").find("expected a distribution"),
            std::string::npos);
}

TEST(SweepSpec, AScenarioNameTheSystemRefusesIsRefusedAtItsLineNotThrownPast) {
  // Found by config.fuzz_files: a name longer than a path may be made std::filesystem::exists
  // throw (ENAMETOOLONG), past every reader's error.
  try {
    parseSweepSpec("samples: 1\nscenario: " + std::string(5000, 'a') + "\n", "long.yaml");
    ADD_FAILURE() << "a 5000-character scenario name accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("long.yaml:2: scenario:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(resolveScenario(std::string(5000, 'b'), "--scenario"), std::invalid_argument);
}

TEST(SweepSpec, ShardsAreKOfNFromZero) {
  EXPECT_EQ(parseShard("1/4").index, 1);
  EXPECT_EQ(parseShard("1/4").count, 4);
  for (const char* bad : {"3/2", "2/2", "1", "a/b", "-1/2", "0/0", "1/"})
    EXPECT_THROW(parseShard(bad), std::invalid_argument) << bad;
}

const char* kBody =
    "samples: 50\nseed: 11\nvary:\n"
    "  reference.speed_mps: !Uniform {min: 0.2, max: 0.8}\n"
    "  terrain.features[0].height: !Gaussian {mean: 0.1, stddev: 0.1, min: 0.0, max: 0.25}\n"
    "  terrain.features[0].position[1]: !UniformDiscrete {values: [1.62, -1.62]}\n"
    "grid:\n  controller: [wbc, joint-pd]\n";

TEST(SweepSamples, SampleIsAFunctionOfSeedAndIndexOnly) {
  const SweepSpec big = spec(kBody), small = spec(std::string(kBody).replace(9, 2, "3"));
  ASSERT_EQ(small.samples, 3);
  for (std::int64_t i = 0; i < small.total(); ++i)
    EXPECT_EQ(drawSample(big, i).values, drawSample(small, i).values) << i;
  // The shards partition the samples; each shard draws them as the whole sweep does.
  std::set<std::int64_t> seen;
  const auto whole = sweepSamples(small, Shard{});
  for (int k = 0; k < 3; ++k)
    for (const Sample& s : sweepSamples(small, Shard{k, 3})) {
      EXPECT_TRUE(seen.insert(s.index).second);
      EXPECT_EQ(s.files, whole[static_cast<std::size_t>(s.index)].files);
    }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(small.total()));
  // Another master seed, other draws.
  const SweepSpec other =
      spec(std::string(kBody).replace(std::string(kBody).find("seed: 11"), 8, "seed: 12"));
  EXPECT_NE(drawSample(other, 0).values, drawSample(big, 0).values);
}

TEST(SweepSamples, DrawsFollowTheirDistributions) {
  const SweepSpec s = spec(kBody);
  double sum = 0.0;
  int left = 0;
  std::map<std::string, int> controllers;
  for (std::int64_t i = 0; i < s.total(); ++i) {
    const Sample d = drawSample(s, i);
    const double v = std::stod(d.values[0].second), h = std::stod(d.values[1].second);
    EXPECT_GE(v, 0.2);
    EXPECT_LE(v, 0.8);
    EXPECT_GE(h, 0.0);
    EXPECT_LE(h, 0.25);
    sum += v;
    left += d.values[2].second == "1.62";
    EXPECT_TRUE(d.values[2].second == "1.62" || d.values[2].second == "-1.62");
    ++controllers[d.values[3].second];
  }
  // 100 draws of U(0.2, 0.8): the mean's standard error is 0.017; 4 of them is 0.07.
  EXPECT_NEAR(sum / static_cast<double>(s.total()), 0.5, 0.07);
  EXPECT_GT(left, 25);
  EXPECT_LT(left, 75);
  // The grid: each value on alternate indices, `samples` times.
  EXPECT_EQ(controllers["wbc"], 50);
  EXPECT_EQ(controllers["joint-pd"], 50);
  EXPECT_EQ(drawSample(s, 0).values[3].second, "wbc");
  EXPECT_EQ(drawSample(s, 1).values[3].second, "joint-pd");
}

TEST(SweepSamples, FlattenedFilesReadAsTheBaseWithTheValuesOver) {
  const SweepSpec s = spec(kBody);
  Sample d = drawSample(s, 5);
  flattenSample(s, d);
  ASSERT_EQ(d.files[0].first, "scenario.yaml");
  ASSERT_EQ(d.files[1].first, "terrain.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "walkex_sweep_flatten";
  std::filesystem::create_directories(dir);
  for (const auto& [name, text] : d.files) std::ofstream(dir / name) << text;
  const Scenario flat = loadScenario((dir / "scenario.yaml").string());
  std::vector<config::Override> over;
  for (const auto& [k, v] : d.values) over.push_back({k, v, ""});
  over.push_back({"seed", std::to_string(d.seed), ""});
  const Scenario base = loadScenario(kScenario, over);
  EXPECT_EQ(flat.reference.drive.speed_mps, base.reference.drive.speed_mps);
  EXPECT_EQ(flat.reference.drive.speed_mps, std::stod(d.values[0].second));
  EXPECT_EQ(flat.seed, base.seed);
  EXPECT_EQ(flat.controller, d.values[3].second);
  const terrain::TerrainSpec tf = terrain::loadTerrainSpec(flat.terrain_path);
  const terrain::TerrainSpec tb =
      terrain::loadTerrainSpec(base.terrain_path, base.terrain_overrides);
  ASSERT_EQ(tf.features.size(), 1u);
  EXPECT_EQ(tf.features[0].height, tb.features[0].height);
  EXPECT_EQ(tf.features[0].height, std::stod(d.values[1].second));  // exact: shortest round trip
  EXPECT_EQ(tf.features[0].position, tb.features[0].position);
  std::filesystem::remove_all(dir);
}

TEST(ProcessPool, RecordsExitSignalAndTimeout) {
  const auto dir = std::filesystem::temp_directory_path() / "walkex_pool_test";
  std::filesystem::create_directories(dir);
  const auto job = [&](std::int64_t id, std::function<int()> body, double timeout) {
    Job j;
    j.id = id;
    j.body = std::move(body);
    j.stdout_path = (dir / (std::to_string(id) + ".out")).string();
    j.stderr_path = (dir / (std::to_string(id) + ".err")).string();
    j.timeout_s = timeout;
    return j;
  };
  const std::vector<Job> jobs = {
      job(
          0, [] { return 0; }, 10),
      job(
          1,
          [] {
            std::cout << "out";
            std::cerr << "boom\n";
            return 3;
          },
          10),
      job(
          2,
          [] {
            raise(SIGSEGV);
            return 0;
          },
          10),
      job(
          3,
          [] {
            sleep(30);
            return 0;
          },
          0.3),
      job(
          4, []() -> int { throw std::invalid_argument("bad input"); }, 10)};
  std::map<std::int64_t, JobOutcome> ends;
  EXPECT_EQ(runPool(jobs, 2, [&](const Job& j, const JobOutcome& o) { ends[j.id] = o; }), 0);
  ASSERT_EQ(ends.size(), 5u);
  EXPECT_EQ(ends[0].end, JobOutcome::End::kExited);
  EXPECT_EQ(ends[0].code, 0);
  EXPECT_EQ(ends[1].end, JobOutcome::End::kExited);
  EXPECT_EQ(ends[1].code, 3);
  EXPECT_EQ(fileTail(jobs[1].stdout_path), "out");
  EXPECT_EQ(fileTail(jobs[1].stderr_path), "boom\n");
  EXPECT_EQ(ends[2].end, JobOutcome::End::kSignalled);
  EXPECT_EQ(ends[2].code, SIGSEGV);
  EXPECT_EQ(ends[3].end, JobOutcome::End::kTimedOut);
  EXPECT_LT(ends[3].wall_s, 5.0);
  EXPECT_EQ(ends[4].end, JobOutcome::End::kExited);
  EXPECT_EQ(ends[4].code, 1);
  EXPECT_EQ(fileTail(jobs[4].stderr_path), "walkex: error: bad input\n");
  std::filesystem::remove_all(dir);
}

TEST(SweepStatistics, AgainstClosedForms) {
  // Fisher's tea-tasting table [[3, 1], [1, 3]]: two-sided p = 34/70.
  EXPECT_NEAR(fisherExactTwoSided(3, 1, 1, 3), 34.0 / 70.0, 1e-12);
  // [[10, 0], [0, 10]]: p = 2 / C(20, 10).
  EXPECT_NEAR(fisherExactTwoSided(10, 0, 0, 10), 2.0 / 184756.0, 1e-15);
  EXPECT_DOUBLE_EQ(fisherExactTwoSided(5, 5, 5, 5), 1.0);
  // Mann–Whitney: disjoint samples of 3 and 3 give U = 0 (all of the first below); z > 0.
  const MannWhitney mw = mannWhitney({1, 2, 3}, {4, 5, 6});
  EXPECT_DOUBLE_EQ(mw.u, 0.0);
  EXPECT_GT(mw.z, 0.0);
  // Normal approximation: |U − 4.5| − 0.5 = 4 over sd √5.25: z = 1.7457, p = 0.0809.
  EXPECT_NEAR(mw.p, 0.0808556, 1e-5);
  EXPECT_DOUBLE_EQ(mannWhitney({1, 1}, {1, 1}).p, 1.0);
  // Wilson at 0 of 10: [0, 0.2775]; at 10 of 10: [0.7225, 1].
  Proportion none{0, 10}, all{10, 10};
  EXPECT_NEAR(none.wilson95().second, 0.277528, 1e-5);
  EXPECT_NEAR(all.wilson95().first, 0.722472, 1e-5);
}

}  // namespace
}  // namespace walkex::harness::sweep

namespace walkex::harness::sweep {
namespace {

TEST(SweepSamples, TwinKeysAreSampledAndCheckedAgainstTheMachine) {
  const SweepSpec s = parseSweepSpec(
      "scenario: " + std::string(WALKEX_ASSETS_DIR) + "/scenarios/drive_over_bump.yaml\n" +
          "samples: 3\nvary:\n  twin.links.CABIN.mass_scale: !Uniform {min: 1.0, max: 1.2}\n" +
          "set:\n  faults: [{type: weak_actuator, joint: LF_HFE, scale: 0.5, start_s: 2}]\n",
      "twin_sweep.yaml");
  const std::vector<Sample> samples = sweepSamples(s, Shard{});
  ASSERT_EQ(samples.size(), 3u);
  for (const Sample& x : samples) {
    const Scenario sc = parseScenario(x.files[0].second, "runs/0/scenario.yaml");
    ASSERT_EQ(sc.twin.links.count("CABIN"), 1u);
    const double m = sc.twin.links.at("CABIN").mass_scale;
    EXPECT_GE(m, 1.0);
    EXPECT_LE(m, 1.2);
    ASSERT_EQ(sc.faults.size(), 1u);
    EXPECT_EQ(sc.faults[0].on_joint.joint, "LF_HFE");
  }
  // A name the machine does not have is refused before anything runs, at the sweep's line.
  try {
    sweepSamples(
        parseSweepSpec("scenario: " + std::string(WALKEX_ASSETS_DIR) +
                           "/scenarios/drive_over_bump.yaml\nsamples: 1\nvary:\n"
                           "  twin.links.CABBIN.mass_scale: !Uniform {min: 1.0, max: 1.2}\n",
                       "twin_sweep.yaml"),
        Shard{});
    ADD_FAILURE() << "an unknown link accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("twin_sweep.yaml:4: vary.twin.links.CABBIN.mass_scale"),
              std::string::npos)
        << e.what();
  }
}

// The shipped sweep files are read and every sample checked as `walkex sweep` does before its
// first run; shipped.yaml (the docs' generated tables) covers every shipped scenario with both
// controllers at three seeds.
TEST(SweepSpec, EveryShippedSweepFileIsReadAndEverySampleChecked) {
  const std::filesystem::path assets(WALKEX_ASSETS_DIR);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(assets / "sweeps")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    SCOPED_TRACE(entry.path().string());
    const SweepSpec s = loadSweepSpec(entry.path().string());
    EXPECT_FALSE(sweepSamples(s, Shard{}).empty());
  }
  EXPECT_GE(files, 6);

  std::set<std::pair<std::string, std::string>> runs;
  const SweepSpec shipped = loadSweepSpec((assets / "sweeps" / "shipped.yaml").string());
  for (const Sample& sample : sweepSamples(shipped, Shard{}))
    runs.insert({sample.family, sample.label()});
  std::set<std::string> families;
  for (const auto& run : runs) families.insert(run.first);
  int scenarios = 0;
  for (const auto& entry : std::filesystem::directory_iterator(assets / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenarios;
    EXPECT_TRUE(families.count(entry.path().stem().string())) << entry.path().stem();
  }
  EXPECT_EQ(runs.size(), static_cast<std::size_t>(scenarios) * 2 * 3);
}

}  // namespace
}  // namespace walkex::harness::sweep
