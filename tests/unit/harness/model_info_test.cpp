// `walkex model-info`: the JSON a script reads, and the CLI's one-line errors.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "walkex/harness/model_info.hpp"
#include "walkex/harness/plan_command.hpp"
#include "walkex/harness/twin_command.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/plan_file.hpp"

namespace walkex::harness {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const model::Model& heap() {
  static const model::Model m =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return m;
}

TEST(ModelInfo, JsonHasTheDocumentedKeysAndValues) {
  const auto j = nlohmann::json::parse(modelInfoJson(heap()));
  EXPECT_EQ(j.at("n_q"), 30);
  EXPECT_EQ(j.at("n_u"), 29);
  EXPECT_EQ(j.at("n_joints"), 23);
  EXPECT_NEAR(j.at("total_mass_kg").get<double>(), 14631.0, 1.0);
  ASSERT_EQ(j.at("com_nominal").size(), 3u);
  const auto& wheels = j.at("wheel_centers_nominal");
  for (const char* w :
       {"LF_WHEEL_CENTER", "RF_WHEEL_CENTER", "LH_WHEEL_CENTER", "RH_WHEEL_CENTER"}) {
    ASSERT_TRUE(wheels.contains(w)) << w;
    EXPECT_NEAR(wheels.at(w)[2].get<double>(), -0.31, 0.015) << w;
  }
  ASSERT_EQ(j.at("joints").size(), 23u);
  const auto& first = j.at("joints")[0];
  EXPECT_EQ(first.at("name"), "LF_HAA");
  for (const char* key :
       {"name", "type", "mode", "encoder", "lower", "upper", "velocity", "effort"})
    EXPECT_TRUE(first.contains(key)) << key;
  for (const auto& jt : j.at("joints")) {
    if (jt.at("name") == "LF_WHEEL") {
      EXPECT_EQ(jt.at("mode"), "velocity");
      EXPECT_EQ(jt.at("encoder"), false);
      EXPECT_TRUE(jt.at("lower").is_null());
      EXPECT_EQ(jt.at("type"), "continuous");
    }
    if (jt.at("name") == "TELE") {
      EXPECT_EQ(jt.at("type"), "prismatic");
    }
  }
}

using test::CliRun;
using test::runCli;

TEST(ModelInfoCli, PrintsJson) {
  const CliRun r = runCli("model-info --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("n_u"), 29);
}

TEST(ModelInfoCli, BadFileGivesOneLineErrorAndNonZeroExit) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_cli_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto bad = dir / "machine.yaml";
  std::ofstream(bad) << "joints:\n  LF_HAA:\n    mode: hover\n";
  const CliRun r = runCli("model-info --machine " + bad.string());
  std::filesystem::remove_all(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("machine.yaml:3"));
  EXPECT_THAT(r.out, HasSubstr("joints.LF_HAA.mode"));
}

TEST(ModelInfoCli, UnknownOptionIsAUsageError) {
  const CliRun r = runCli("model-info --frobnicate");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("frobnicate"));
}

TEST(TerrainCli, WritesTruthMapAndDescription) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_terrain_cli_" + std::to_string(getpid()));
  const CliRun r = runCli(std::string("terrain ") + WALKEX_ASSETS_DIR +
                          "/terrain/hills_bumps.yaml --seed 3 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* f :
       {"truth.pgm", "truth.png", "truth.csv", "map.pgm", "map.png", "map.csv", "terrain.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream in(dir / "terrain.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("seed"), 3);
  EXPECT_EQ(j.at("features").size(), 22u);
  EXPECT_DOUBLE_EQ(j.at("map").at("resolution_m").get<double>(), 0.4);
  std::filesystem::remove_all(dir);
}

TEST(TerrainCli, BadSpecGivesOneLineErrorAndNonZeroExit) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_terrain_bad_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "resolution: 0.1\nnoise: {amplitude: 0.1, octaves: -2}\n";
  const CliRun r =
      runCli("terrain " + (dir / "bad.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("bad.yaml:2"));
  EXPECT_THAT(r.out, HasSubstr("noise.octaves"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));  // nothing written for a bad spec
  std::filesystem::remove_all(dir);
}

TEST(TwinCli, WritesLogAndRunJsonWithTheDocumentedMetrics) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_twin_cli_" + std::to_string(getpid()));
  const CliRun r = runCli(std::string("twin --terrain ") + WALKEX_ASSETS_DIR +
                          "/terrain/flat_firm.yaml --duration 1 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream in(dir / "run.json");
  const auto run = nlohmann::json::parse(in);
  const auto& m = run.at("metrics");
  for (const char* key :
       {"realtime_factor", "final_base_pose", "base_speed_final_mps", "wheel_normal_force_n",
        "wheel_sinkage_m", "total_normal_force_over_weight"})
    EXPECT_TRUE(m.contains(key)) << key;
  for (const char* w : {"LF", "RF", "LH", "RH"}) {
    EXPECT_GT(m.at("wheel_normal_force_n").at(w).get<double>(), 0.0) << w;
    EXPECT_GT(m.at("wheel_sinkage_m").at(w).get<double>(), 0.0) << w;
  }
  EXPECT_NEAR(m.at("total_normal_force_over_weight").get<double>(), 1.0, 0.05);
  EXPECT_EQ(m.at("crashed"), false);
  std::ifstream log(dir / "log.csv");
  int lines = 0;
  for (std::string line; std::getline(log, line);) ++lines;
  EXPECT_EQ(lines, 1 + 100);  // header + one row per 100 Hz tick
  std::filesystem::remove_all(dir);
}

TEST(TwinCli, StandsStillOnFirmGroundThroughTheHydraulics) {
  // The issue's standing check through the whole twin (actuator dynamics, seal friction, sensor
  // noise and latency): the joint PD hold carries the weight and the machine comes to rest.
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_twin_stand_" + std::to_string(getpid()));
  TwinCommand cmd;
  cmd.terrain_path = std::string(WALKEX_ASSETS_DIR) + "/terrain/flat_firm.yaml";
  cmd.duration_s = 3.0;
  cmd.out_dir = dir.string();
  runTwinCommand(cmd);
  std::ifstream in(dir / "run.json");
  const auto m = nlohmann::json::parse(in).at("metrics");
  EXPECT_NEAR(m.at("total_normal_force_over_weight").get<double>(), 1.0, 0.01);
  EXPECT_LT(m.at("base_speed_final_mps").get<double>(), 1e-3);
  RecordProperty("base_speed_final_mps",
                 std::to_string(m.at("base_speed_final_mps").get<double>()));
  std::filesystem::remove_all(dir);
}

TEST(TwinCli, SameSpecAndSeedGiveIdenticalLogs) {
  const auto base =
      std::filesystem::temp_directory_path() / ("walkex_twin_det_" + std::to_string(getpid()));
  const auto logOf = [&](std::uint64_t seed, const char* name) {
    TwinCommand cmd;
    cmd.terrain_path =
        std::string(WALKEX_ASSETS_DIR) + "/terrain/hills_bumps.yaml";  // noise, bumps, mud
    cmd.seed = seed;
    cmd.duration_s = 1.0;
    cmd.out_dir = (base / name).string();
    runTwinCommand(cmd);
    std::ifstream in(base / name / "log.csv");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = logOf(7, "a"), b = logOf(7, "b"), c = logOf(8, "c");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::filesystem::remove_all(base);
}

TEST(RunCli, BadScenarioGivesOneLineErrorAndWritesNothing) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_run_bad_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& text) {
    std::ofstream(dir / "s.yaml") << text;
    return (dir / "s.yaml").string();
  };
  const std::string terrain =
      std::string("terrain: ") + WALKEX_ASSETS_DIR + "/terrain/flat_firm.yaml\n";
  struct Case {
    std::string text, expect;
  } cases[] = {
      {terrain + "duration_s: 1\nreference: {type: jump}\n",
       "s.yaml:3: reference.type: expected one of stand, posture_sine"},
      {terrain + "duration_s: 1\nreference: {type: stand}\npass: {base_rol_max_deg: 1}\n",
       "pass.base_rol_max_deg: unknown metric"},
      {terrain + "duration_s: -1\nreference: {type: stand}\n", "duration_s: expected a number in"},
      {terrain + "duration_s: 1\nreference: {type: stand}\nspeed: 3\n", "speed: unknown key"},
  };
  for (const Case& c : cases) {
    const CliRun r = runCli("run " + write(c.text) + " --out " + (dir / "out").string());
    EXPECT_EQ(r.exit_code, 1) << c.text;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expect));
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  }
  std::filesystem::remove_all(dir);
}

TEST(PlanCli, WritesPlanJsonACsvTheControllerCanLoadAndNodesALaterSolveStartsFrom) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_plan_" + std::to_string(getpid()));
  const CliRun r = runCli(std::string("plan ") + WALKEX_ASSETS_DIR +
                          "/scenarios/plan_drive_crab.yaml --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("iterations"));
  std::ifstream in(dir / "plan.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"solve_time_s", "evaluation_time_s", "iterations", "status",
                          "max_constraint_violation", "final_cost"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_THAT(r.out, HasSubstr("% in the problem's evaluations"));
  // The drive solves with the exact Hessian from the start (planner.yaml): one phase, every
  // iteration Newton's, said so.
  ASSERT_GT(j.at("iterations").get<int>(), 0);
  EXPECT_EQ(j.at("newton_iterations").get<int>(), j.at("iterations").get<int>()) << j.at("phases");
  EXPECT_EQ(j.at("phases").get<std::string>(), "exact/mumps " +
                                                   std::to_string(j["iterations"].get<int>()) +
                                                   " " + j["status"].get<std::string>());
  EXPECT_THAT(r.out, HasSubstr(std::to_string(j["iterations"].get<int>()) +
                               " iterations with the exact Hessian"));
  // From the standing start the Lagrangian's Hessian is not convex (the rolling rows' curvature):
  // Ipopt's inertia correction shifts it at some iterations (docs/plan-decisions.md).
  EXPECT_GT(j.at("regularized_iterations").get<int>(), 0);
  EXPECT_LE(j.at("regularized_iterations").get<int>(), j["iterations"].get<int>());
  EXPECT_LT(j["max_constraint_violation"].get<double>(), 1e-5);
  // The plan's own self-collision check (FCL on the URDF's shapes): clear, and said so.
  EXPECT_TRUE(j["self_collision"]["clear"].get<bool>());
  EXPECT_GE(j["self_collision"]["closest_m"].get<double>(),
            j["self_collision"]["min_distance_m"].get<double>());
  EXPECT_EQ(j["self_collision"]["links"].size(), 2u);
  EXPECT_THAT(r.out, HasSubstr("arm closest to the body and front legs"));
  // The CSV reads back into the Reference the controller tracks: the same samples.
  const model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const interface::Reference ref = plan::readPlanCsv((dir / "plan.csv").string(), m);
  EXPECT_NEAR(ref.period(), 0.01, 1e-9);
  EXPECT_NEAR(ref.startTime(), j["start_time_s"].get<double>(), 1e-9);
  EXPECT_NEAR(ref.endTime() - ref.startTime(), j["duration_s"].get<double>(), 0.011);
  const Eigen::VectorXd& qN = ref.points().back().q;
  EXPECT_EQ(j.at("first_guess").at("qp_steps").get<int>(), 0);  // off for the drive in planner.yaml
  EXPECT_EQ(j.at("linear_solver").get<std::string>(), "mumps");
  EXPECT_TRUE(j.at("linear_solver_time_s").is_null());  // not seen through MUMPS
  EXPECT_FALSE(j.contains("linear_solver_calls"));
  EXPECT_NEAR(qN[0], j["goal"]["x_m"].get<double>(), 0.02);
  EXPECT_NEAR(qN[1], j["goal"]["y_m"].get<double>(), 0.02);
  // Started from its own nodes, the same solve ends where it was in a fraction of the iterations.
  const auto warm_dir = dir.string() + "_warm";
  const std::string crab = std::string(WALKEX_ASSETS_DIR) + "/scenarios/plan_drive_crab.yaml";
  const CliRun w = runCli("plan " + crab + " --warm " + dir.string() + " --out " + warm_dir);
  ASSERT_EQ(w.exit_code, 0) << w.out;
  std::ifstream win(std::filesystem::path(warm_dir) / "plan.json");
  const nlohmann::json wj = nlohmann::json::parse(win);
  EXPECT_TRUE(wj["warm_start"]["used"].get<bool>());
  EXPECT_TRUE(wj["warm_start"]["multipliers"].get<bool>());  // plan_nodes.json holds them
  EXPECT_LT(wj["iterations"].get<int>(), j["iterations"].get<int>() / 3);
  EXPECT_NEAR(wj["final_cost"].get<double>(), j["final_cost"].get<double>(),
              1e-3 * j["final_cost"].get<double>());
  RecordProperty("cold_iterations", std::to_string(j["iterations"].get<int>()));
  RecordProperty("warm_iterations", std::to_string(wj["iterations"].get<int>()));
  // A drive to a goal a third of a metre further takes longer (other nodes): the plan is
  // resampled onto it and used.
  {
    std::ifstream sin(crab);
    std::string text((std::istreambuf_iterator<char>(sin)), std::istreambuf_iterator<char>());
    text.replace(text.find("forward_m: 3.0, left_m: 2.0"), 27, "forward_m: 3.25, left_m: 2.25");
    text.replace(text.find("../terrain/"), 11, std::string(WALKEX_ASSETS_DIR) + "/terrain/");
    std::filesystem::create_directories(warm_dir + "_far");
    std::ofstream(warm_dir + "_far/far.yaml") << text;
  }
  const CliRun far = runCli("plan " + warm_dir + "_far/far.yaml --warm " + dir.string() +
                            " --out " + warm_dir + "_far/out");
  ASSERT_EQ(far.exit_code, 0) << far.out;
  std::ifstream fin(std::filesystem::path(warm_dir + "_far/out") / "plan.json");
  const nlohmann::json fj = nlohmann::json::parse(fin);
  EXPECT_TRUE(fj["warm_start"]["used"].get<bool>());
  EXPECT_GT(fj["duration_s"].get<double>(), j["duration_s"].get<double>());
  RecordProperty("farther_goal_warm_iterations", std::to_string(fj["iterations"].get<int>()));
  // A plan of other nodes whose duration the file does not say cannot be resampled: said, and
  // solved from the guess.
  std::filesystem::create_directories(warm_dir + "_short");
  {
    Eigen::MatrixXd x, xd;
    EXPECT_NEAR(plan::readPlanNodes((dir / "plan_nodes.json").string(), x, xd),
                j["duration_s"].get<double>(), 1e-9);
    const std::string nodes = warm_dir + "_short/plan_nodes.json";
    plan::writePlanNodes(nodes, x.leftCols(3), xd.leftCols(3), 5.0);
    std::ifstream nodes_in(nodes);
    nlohmann::json n = nlohmann::json::parse(nodes_in);
    n.erase("duration_s");
    std::ofstream(nodes) << n.dump();
  }
  const CliRun bad =
      runCli("plan " + crab + " --warm " + warm_dir + "_short --out " + warm_dir + "_short/out");
  EXPECT_EQ(bad.exit_code, 0) << bad.out;
  EXPECT_THAT(bad.out,
              HasSubstr("warm start not used: 3 nodes of 29 coordinates and no duration_s"));
  EXPECT_THAT(
      runCli("plan " + crab + " --warm " + warm_dir + "_none --out " + warm_dir + "_none").out,
      HasSubstr("--warm: " + warm_dir + "_none/plan_nodes.json not found"));
  for (const std::string& d : {dir.string(), warm_dir, warm_dir + "_short", warm_dir + "_far"})
    std::filesystem::remove_all(d);
}

TEST(PlanCli, PlanJsonGivesOurLinearSolversTimeAndCalls) {
  PlannedManeuver m;
  auto& r = m.plan.report;
  r.solve_time_s = 2.0;
  r.linear_solver = "normal-equations";
  r.linear_solver_s = 1.25;
  r.kkt.factorizations = 170;
  r.kkt.singular = 7;
  r.kkt.solves = 2500;
  r.kkt.factorization_s = 0.7;
  r.kkt.solve_s = 0.35;
  const nlohmann::json j = planSummary(m);
  EXPECT_EQ(j.at("linear_solver").get<std::string>(), "normal-equations");
  EXPECT_DOUBLE_EQ(j.at("linear_solver_time_s").get<double>(), 1.25);
  const auto& c = j.at("linear_solver_calls");
  EXPECT_EQ(c.at("factorizations").get<int>(), 170);
  EXPECT_EQ(c.at("singular").get<int>(), 7);
  EXPECT_EQ(c.at("wrong_inertia").get<int>(), 0);
  EXPECT_EQ(c.at("solves").get<int>(), 2500);
  EXPECT_DOUBLE_EQ(c.at("factorization_s").get<double>(), 0.7);
  EXPECT_DOUBLE_EQ(c.at("solve_s").get<double>(), 0.35);
}

TEST(PlanCli, TheProgressPrinterWritesAtTheStartAndThenAtMostEveryInterval) {
  std::ostringstream out;
  const plan::nlp::ProgressFn print = harness::progressPrinter(out, "walkex plan: ", 5.0);
  for (const auto& [it, t] : std::vector<std::pair<int, double>>{
           {0, 0.0}, {40, 1.0}, {200, 5.6}, {230, 6.0}, {400, 11.0}})
    print({it, 2.5, 3e-3, 0.1, t});
  EXPECT_EQ(out.str(),
            "walkex plan: iteration 0, cost 2.5, constraint violation 3.0e-03, 0 s\n"
            "walkex plan: iteration 200, cost 2.5, constraint violation 3.0e-03, 6 s\n"
            "walkex plan: iteration 400, cost 2.5, constraint violation 3.0e-03, 11 s\n");
}

TEST(PlanCli, APlannerFileOfTheUsersIsTheOneReadAndItsErrorsNameItsLine) {
  // `walkex plan --planner FILE`: the file given, not the assets' planner.yaml, is read; a wrong
  // value in it is named by that file and line before anything is solved.
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_planner_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ifstream in(std::string(WALKEX_ASSETS_DIR) + "/plan/planner.yaml");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  int tol_line = 0;
  for (std::size_t i = 0; i < lines.size() && tol_line == 0; ++i)
    if (lines[i].rfind("  tol:", 0) == 0) {
      lines[i] = "  tol: abc";
      tol_line = static_cast<int>(i) + 1;
    }
  ASSERT_GT(tol_line, 0) << "planner.yaml has no ipopt.tol line";
  const std::string planner = (dir / "mine.yaml").string();
  {
    std::ofstream out(planner);
    for (const auto& line : lines) out << line << "\n";
  }
  PlanCommand cmd;
  cmd.scenario_path = std::string(WALKEX_ASSETS_DIR) + "/scenarios/plan_drive_crab.yaml";
  cmd.planner_config = planner;
  cmd.out_dir = (dir / "out").string();
  try {
    runPlanCommand(cmd);
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr(planner + ":" + std::to_string(tol_line) +
                                    ": ipopt.tol: expected a number, got 'abc'"));
  }
  EXPECT_FALSE(
      std::filesystem::exists(dir / "out" / "plan.json"));  // nothing written for a plan never made
  std::filesystem::remove_all(dir);
}

TEST(PlanCli, PlanNodesReadBackAndABadFileIsNamed) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_nodes_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(29, 5), xd = Eigen::MatrixXd::Random(29, 5);
  plan::writePlanNodes((dir / "n.json").string(), x, xd, 12.5);
  Eigen::MatrixXd rx, rxd;
  EXPECT_EQ(plan::readPlanNodes((dir / "n.json").string(), rx, rxd), 12.5);
  EXPECT_EQ(rx, x);  // doubles written to round-trip exactly
  EXPECT_EQ(rxd, xd);
  std::ofstream(dir / "old.json") << R"({"coordinates": 1, "nodes": 1, "x": [[1]], "xd": [[2]]})";
  EXPECT_EQ(plan::readPlanNodes((dir / "old.json").string(), rx, rxd),
            0.0);  // before the duration was written
  std::ofstream(dir / "neg.json")
      << R"({"coordinates": 1, "nodes": 1, "duration_s": -3, "x": [[1]], "xd": [[2]]})";
  try {
    plan::readPlanNodes((dir / "neg.json").string(), rx, rxd);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("neg.json: duration_s: expected a positive duration, got -3"));
  }
  std::ofstream(dir / "bad.json")
      << R"({"coordinates": 2, "nodes": 2, "x": [[1, 2], [3]], "xd": [[1, 2], [3, 4]]})";
  try {
    plan::readPlanNodes((dir / "bad.json").string(), rx, rxd);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.json: x[1]: expected 2 coordinates"));
  }
  std::ofstream(dir / "text.json") << "nodes";
  EXPECT_THROW(plan::readPlanNodes((dir / "text.json").string(), rx, rxd), std::runtime_error);
  // The solve's multipliers round-trip with the nodes; a file without them reads as none.
  plan::nlp::Duals duals{Eigen::VectorXd::Random(2 * 29 * 5), Eigen::VectorXd::Random(2 * 29 * 5),
                         Eigen::VectorXd::Random(17)};
  plan::writePlanNodes((dir / "d.json").string(), x, xd, 12.5, &duals);
  plan::nlp::Duals read;
  EXPECT_EQ(plan::readPlanNodes((dir / "d.json").string(), rx, rxd, &read), 12.5);
  EXPECT_EQ(read.lower, duals.lower);
  EXPECT_EQ(read.upper, duals.upper);
  EXPECT_EQ(read.constraints, duals.constraints);
  plan::readPlanNodes((dir / "n.json").string(), rx, rxd, &read);
  EXPECT_TRUE(read.empty());
  std::ofstream(dir / "short.json") << R"({"coordinates": 1, "nodes": 1, "x": [[1]], "xd": [[2]],
    "multipliers": {"bounds_lower": [0], "bounds_upper": [0, 0], "constraints": []}})";
  try {
    plan::readPlanNodes((dir / "short.json").string(), rx, rxd, &read);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("short.json: multipliers: expected 2 bound multipliers each"));
  }
  std::ofstream(dir / "nolist.json") << R"({"coordinates": 1, "nodes": 1, "x": [[1]], "xd": [[2]],
    "multipliers": {"bounds_lower": [0, 0], "bounds_upper": [0, 0]}})";
  try {
    plan::readPlanNodes((dir / "nolist.json").string(), rx, rxd, &read);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("nolist.json: multipliers.constraints: expected an array of numbers"));
  }
  std::filesystem::remove_all(dir);
}

TEST(RunCli, TracksASavedPlanAndRefusesOneThatStartsElsewhere) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_runplan_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string crab = std::string(WALKEX_ASSETS_DIR) + "/scenarios/plan_drive_crab.yaml";
  ASSERT_EQ(runCli("plan " + crab + " --out " + (dir / "plan").string()).exit_code, 0);
  // The same scenario, shorter: its first seconds on the saved plan.
  std::ifstream src(crab);
  std::string text((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
  text = std::regex_replace(text, std::regex("duration_s: [0-9.]+"), "duration_s: 5");
  text = std::regex_replace(text, std::regex("terrain: \\.\\./"),
                            std::string("terrain: ") + WALKEX_ASSETS_DIR + "/");
  std::ofstream(dir / "short.yaml") << text;
  const std::string scenario = (dir / "short.yaml").string();

  const CliRun ok = runCli("run " + scenario + " --plan " + (dir / "plan").string() + " --out " +
                           (dir / "run").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_THAT(ok.out, Not(HasSubstr("planning")));
  std::ifstream run_in(dir / "run" / "run.json"), plan_in(dir / "plan" / "plan.json");
  const nlohmann::json run = nlohmann::json::parse(run_in), plan = nlohmann::json::parse(plan_in);
  EXPECT_EQ(run["plan"]["from"].get<std::string>(), (dir / "plan").string());
  EXPECT_EQ(run["plan"]["iterations"], plan["iterations"]);
  EXPECT_EQ(run["plan"]["final_cost"], plan["final_cost"]);
  EXPECT_LT(run["metrics"]["base_xy_err_rms_m"].get<double>(), 0.05);  // tracked, not just read
  // Planned in the run instead, the same figures to the last bit: the saved plan is the plan
  // (plan.csv keeps every double exactly; a stepping run in clay moved 1.5 cm with 9 digits).
  const CliRun inline_run = runCli("run " + scenario + " --out " + (dir / "inline").string());
  ASSERT_EQ(inline_run.exit_code, 0) << inline_run.out;
  std::ifstream inline_in(dir / "inline" / "run.json");
  const nlohmann::json planned = nlohmann::json::parse(inline_in);
  for (const char* metric :
       {"base_xy_err_rms_m", "base_yaw_err_rms_deg", "base_xy_err_final_m", "reference_lag_s"})
    EXPECT_EQ(run["metrics"][metric].get<double>(), planned["metrics"][metric].get<double>())
        << metric;

  // The same plan 5 cm to the side: refused in one line, nothing written.
  const model::Model& m = heap();
  const interface::Reference ref = plan::readPlanCsv((dir / "plan" / "plan.csv").string(), m);
  std::vector<interface::ReferencePoint> pts = ref.points();
  for (interface::ReferencePoint& p : pts) p.q[1] += 0.05;
  std::filesystem::create_directories(dir / "moved");
  plan::writePlanCsv((dir / "moved" / "plan.csv").string(), m,
                     interface::Reference(ref.startTime(), ref.period(), std::move(pts)));
  std::filesystem::copy_file(dir / "plan" / "plan.json", dir / "moved" / "plan.json");
  const CliRun moved = runCli("run " + scenario + " --plan " + (dir / "moved").string() +
                              " --out " + (dir / "run2").string());
  EXPECT_EQ(moved.exit_code, 1);
  EXPECT_EQ(std::count(moved.out.begin(), moved.out.end(), '\n'), 1) << moved.out;
  EXPECT_THAT(moved.out, HasSubstr("starts 0.05 off where this scenario's machine stands (base_y"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run2"));

  // Cut to a tenth of its rows: refused against plan.json's duration. A plan.json nested
  // deeper than any `walkex plan` writes: refused while parsed (it overflowed the stack).
  {
    std::ifstream full(dir / "plan" / "plan.csv");
    std::ofstream cut(dir / "moved" / "plan.csv");
    std::string line;
    for (size_t k = 0; k <= ref.points().size() / 10 && std::getline(full, line); ++k)
      cut << line << "\n";
  }
  std::filesystem::copy_file(dir / "plan" / "plan.json", dir / "moved" / "plan.json",
                             std::filesystem::copy_options::overwrite_existing);
  const CliRun cut = runCli("run " + scenario + " --plan " + (dir / "moved").string() + " --out " +
                            (dir / "run2").string());
  EXPECT_EQ(cut.exit_code, 1);
  EXPECT_THAT(cut.out, HasSubstr("a file cut short"));
  std::filesystem::copy_file(dir / "plan" / "plan.csv", dir / "moved" / "plan.csv",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "moved" / "plan.json")
      << "{\"converged\": true, \"x\": " << std::string(100000, '[') << std::string(100000, ']')
      << "}";
  const CliRun deep = runCli("run " + scenario + " --plan " + (dir / "moved").string() + " --out " +
                             (dir / "run2").string());
  EXPECT_EQ(deep.exit_code, 1);
  EXPECT_THAT(deep.out, HasSubstr("nested deeper than"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run2"));

  // No plan.json, and a scenario that is not planned.
  std::filesystem::remove(dir / "moved" / "plan.json");
  EXPECT_THAT(runCli("run " + scenario + " --plan " + (dir / "moved").string()).out,
              HasSubstr("plan.json not found"));
  const CliRun scripted =
      runCli("run " + std::string(WALKEX_ASSETS_DIR) + "/scenarios/stand_flat.yaml --plan " +
             (dir / "plan").string() + " --out " + (dir / "run3").string());
  EXPECT_EQ(scripted.exit_code, 1);
  EXPECT_THAT(scripted.out, HasSubstr("is not a planned maneuver"));
  std::filesystem::remove_all(dir);
}

TEST(PlanCli, BadPlanFileNamesLineAndColumn) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_planbad_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  std::ofstream(dir / "wrong.csv") << "t,x\n0,1\n";
  try {
    plan::readPlanCsv((dir / "wrong.csv").string(), m);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("wrong.csv:1: column 2: expected 'base_x'"));
  }
  std::filesystem::remove_all(dir);
}

TEST(PlanCli, ARowNoMachineCouldBeAskedForIsRefusedNamingIt) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_planrow_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const model::Model& m = heap();
  std::vector<interface::ReferencePoint> pts(4, interface::ReferencePoint(m));
  for (interface::ReferencePoint& p : pts) p.q[6] = 1.0, p.q[2] = 0.86;
  const model::Joint* limited = nullptr;
  for (const model::Joint& j : m.joints())
    if (!j.continuous && limited == nullptr) limited = &j;
  ASSERT_NE(limited, nullptr);
  for (interface::ReferencePoint& p : pts)
    p.q[limited->q_index] = 0.5 * (limited->limits.lower + limited->limits.upper);
  plan::writePlanCsv((dir / "ok.csv").string(), m, interface::Reference(1.0, 0.01, pts));
  ASSERT_EQ(plan::readPlanCsv((dir / "ok.csv").string(), m).points().size(), 4u);
  std::ifstream in(dir / "ok.csv");
  std::vector<std::string> rows;
  for (std::string l; std::getline(in, l);) rows.push_back(l);
  // Row 3 (the second sample) with one cell replaced: column `col` (0-based) → `value`.
  const auto refusal = [&](size_t row, size_t col, const std::string& value) {
    std::vector<std::string> r = rows;
    std::vector<std::string> cells;
    std::stringstream ss(r[row - 1]);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    cells.at(col) = value;
    std::string joined;
    for (size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
    r[row - 1] = joined;
    std::ofstream out(dir / "bad.csv");
    for (const std::string& l : r) out << l << "\n";
    out.close();
    try {
      plan::readPlanCsv((dir / "bad.csv").string(), m);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(refusal(3, 3, "nan"), HasSubstr("bad.csv:3: base_z: expected a finite number"));
  EXPECT_THAT(refusal(3, 3, "inf"), HasSubstr("bad.csv:3: base_z: expected a finite number"));
  EXPECT_THAT(refusal(3, 1, "1e308"), HasSubstr("bad.csv:3: base_x: expected a finite number"));
  EXPECT_THAT(refusal(3, 7, "0"), HasSubstr("bad.csv:3: base_qx..base_qw: expected a unit"));
  EXPECT_THAT(refusal(4, 0, "1.01"), HasSubstr("bad.csv:4: t: expected 1.02"));
  EXPECT_THAT(refusal(3, 0, "0.5"), HasSubstr("bad.csv:3: t: expected increasing times"));
  EXPECT_THAT(refusal(3, 8 + static_cast<size_t>(limited->index),
                      std::to_string(limited->limits.upper + 3.0)),
              HasSubstr("bad.csv:3: q_" + limited->name + ": "));
  std::filesystem::remove_all(dir);
}

TEST(PlanCli, APlanWithCrlfLineEndsReadsTheSame) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_plancrlf_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const model::Model& m = heap();
  std::vector<interface::ReferencePoint> pts(3, interface::ReferencePoint(m));
  for (size_t k = 0; k < pts.size(); ++k)
    pts[k].q[0] = 0.5 * static_cast<double>(k), pts[k].q[6] = 1.0;
  plan::writePlanCsv((dir / "lf.csv").string(), m, interface::Reference(1.0, 0.01, pts));
  std::ifstream in(dir / "lf.csv");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "crlf.csv", std::ios::binary)
      << std::regex_replace(text, std::regex("\n"), "\r\n");
  const interface::Reference ref = plan::readPlanCsv((dir / "crlf.csv").string(), m);
  ASSERT_EQ(ref.points().size(), 3u);
  EXPECT_DOUBLE_EQ(ref.points()[2].q[0], 1.0);
  EXPECT_NEAR(ref.startTime(), 1.0, 1e-9);
  std::filesystem::remove_all(dir);
}

TEST(PlanCli, ANonPlanScenarioIsRefused) {
  const CliRun r = runCli(std::string("plan ") + WALKEX_ASSETS_DIR +
                          "/scenarios/stand_flat.yaml --out /tmp/walkex_never");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.out, HasSubstr("reference.type: not a planned maneuver"));
  EXPECT_FALSE(std::filesystem::exists("/tmp/walkex_never"));
}

TEST(PlanCli, APlanWithAConstraintLeftOutSaysSoAndIsNotRun) {
  // `walkex plan --leave-out side_slip` (a diagnosis, docs/plan-decisions.md "What the iterations
  // are"): plan.json names what was left out, the CLI says so, and `walkex run --plan` refuses the
  // plan.
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_leave_out_" + std::to_string(getpid()));
  const std::string scenario = std::string(WALKEX_ASSETS_DIR) + "/scenarios/plan_drive_crab.yaml";
  const CliRun r = runCli("plan " + scenario + " --out " + dir.string() + " --leave-out side_slip");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("solved with [\"side_slip\"] left out: a diagnosis"));
  std::ifstream in(dir / "plan.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("left_out"), nlohmann::json::array({"side_slip"}));
  const model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  try {
    loadSavedPlan(dir.string(), m, m.nominalConfiguration());
    ADD_FAILURE() << "a plan solved without its side-slip rows was taken for a run";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("solved with [\"side_slip\"] left out"));
  }
  const CliRun bad =
      runCli("plan " + scenario + " --out " + (dir / "bad").string() + " --leave-out wheel_slip");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.out, HasSubstr("--leave-out: wheel_slip not in {wheel_contact,"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  std::filesystem::remove_all(dir);
}

TEST(CanCli, LoadAndReplay) {
  const CliRun load = runCli("can-load --rate 100 --bitrate 1000000");
  ASSERT_EQ(load.exit_code, 0) << load.out;
  EXPECT_THAT(load.out, HasSubstr("bus 0 (legs + wheels)"));
  EXPECT_THAT(load.out, HasSubstr("bus 1 (arm + cabin)"));
  EXPECT_THAT(load.out, ::testing::Not(HasSubstr("ABOVE 50")));
  const CliRun slow = runCli("can-load --bitrate 250000");
  EXPECT_THAT(slow.out, HasSubstr("ABOVE 50"));  // 250 kbit/s cannot carry it
  EXPECT_NE(runCli("can-load --bitrate 5").exit_code, 0);

  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_replay_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  {
    // A sync frame, then a command frame with a bad CRC, then garbage.
    std::ofstream o(dir / "a.log");
    o << "(1.000000) can0 080#0100\n(1.000100) can0 100#0000000000000000\n";
  }
  const CliRun ok = runCli("can-replay " + (dir / "a.log").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_THAT(ok.out, HasSubstr("sync_0"));
  EXPECT_THAT(ok.out, HasSubstr("sync.tick=1 count"));
  EXPECT_THAT(ok.out, HasSubstr("command_0_0"));
  EXPECT_THAT(ok.out, HasSubstr("CRC ERROR"));
  {
    std::ofstream o(dir / "b.log");
    o << "(1.000000) can0 080#0100\nnot a frame\n";
  }
  const CliRun bad = runCli("can-replay " + (dir / "b.log").string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.out, HasSubstr("b.log:2: expected"));
  std::filesystem::remove_all(dir);
}

TEST(TwinCli, BadTerrainGivesOneLineError) {
  const CliRun r = runCli("twin --terrain /nonexistent.yaml --duration 1 --out /tmp/never");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("/nonexistent.yaml"));
  EXPECT_FALSE(std::filesystem::exists("/tmp/never"));
}

}  // namespace
}  // namespace walkex::harness
