// The field runner rehearsed against the twin in another process, over loopback UDP, in real
// time: `walkex ecu-sim` and `walkex field` as separate processes, as they run in the field. These
// tests run one at a time (RUN_SERIAL): their timing figures are the machine's, not a neighbour's.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "subprocess.hpp"
#include "walkex/can/candump_log.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/standing_start.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/plan_file.hpp"
#include "walkex/terrain/generate.hpp"

namespace walkex::harness {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kCli = WALKEX_CLI;
const std::string kAssets = WALKEX_ASSETS_DIR;

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class FieldRehearsal : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("walkex_field_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    static int next = 0;
    port_ = 32000 + static_cast<int>(getpid() % 400) * 40 + 4 * (next++ % 10);
    bus_ = "udp:127.0.0.1:" + std::to_string(port_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  /// ecu-sim on the test's bus, waited for until it answers.
  std::unique_ptr<test::Subprocess> startEcuSim(const std::string& scenario, double duration_s,
                                                const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {kCli,         "ecu-sim",
                                     "--bus",      bus_,
                                     "--scenario", scenario,
                                     "--duration", std::to_string(duration_s),
                                     "--out",      (dir_ / "sim").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    auto p = std::make_unique<test::Subprocess>(args, (dir_ / "sim.txt").string());
    EXPECT_TRUE(p->waitForOutput("ready on", 30.0)) << p->output();
    return p;
  }
  std::vector<std::string> fieldArgs(const std::vector<std::string>& extra) const {
    std::vector<std::string> args = {kCli, "field", "--bus",
                                     bus_, "--out", (dir_ / "field").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  /// A standing maneuver of `seconds` on flat firm ground, as a scenario file.
  std::string standScenario(double seconds) const {
    const fs::path p = dir_ / "stand_short.yaml";
    std::ofstream(p) << "terrain: " << kAssets
                     << "/terrain/flat_firm.yaml\nseed: 1\nduration_s: " << seconds
                     << "\nreference: {type: stand}\n";
    return p.string();
  }

  fs::path dir_;
  int port_ = 0;
  std::string bus_;
};

TEST_F(FieldRehearsal, DriveOverBumpInTwoProcessesPassesTheInProcessThresholds) {
  const std::string scenario = kAssets + "/scenarios/drive_over_bump.yaml";
  auto sim = startEcuSim(scenario, 32.0);
  test::Subprocess field(fieldArgs({"--maneuver", "drive_over_bump", "--yes"}),
                         (dir_ / "field.txt").string());
  ASSERT_EQ(field.wait(60.0), 0) << field.output();
  EXPECT_THAT(field.output(), HasSubstr("→ GO"));
  sim->signal(SIGINT);
  ASSERT_EQ(sim->wait(20.0), 0) << sim->output();

  test::Subprocess report({kCli, "rehearsal-report", "--field", (dir_ / "field").string(), "--sim",
                           (dir_ / "sim").string(), "--scenario", scenario},
                          (dir_ / "report.txt").string());
  EXPECT_EQ(report.wait(30.0), 0) << report.output();
  const nlohmann::json r = readJson(dir_ / "field" / "rehearsal.json");
  EXPECT_TRUE(r["passed"].get<bool>()) << r["failures"].dump();
  EXPECT_GT(r["ticks_judged"].get<int>(), 2150);  // 22 s at 100 Hz
  EXPECT_EQ(r["ticks_outside_truth"].get<int>(), 0);
  EXPECT_LT(r["metrics"]["est_pos_err_rms_m"].get<double>(), 0.02);
  // The drive happened: 8 m forward, tracked.
  EXPECT_LT(r["metrics"]["base_xy_err_rms_m"].get<double>(), 0.1);

  const nlohmann::json run = readJson(dir_ / "field" / "run.json");
  EXPECT_EQ(run["stop_reason"], "plan_end");
  EXPECT_EQ(run["log"]["rows_dropped"].get<long>(), 0);
  EXPECT_EQ(run["log"]["can_frames_dropped"].get<long>(), 0);
  EXPECT_EQ(static_cast<long>(lines(dir_ / "field" / "log.csv").size()) - 1,
            run["log"]["rows"].get<long>());
  // The twin's truth cut in half: the ticks it no longer covers fail the report, never pass.
  {
    const auto truth = lines(dir_ / "sim" / "truth.csv");
    std::ofstream cut(dir_ / "sim" / "truth.csv");
    for (size_t i = 0; i < truth.size() / 2; ++i) cut << truth[i] << "\n";
  }
  test::Subprocess cut_report(
      {kCli, "rehearsal-report", "--field", (dir_ / "field").string(), "--sim",
       (dir_ / "sim").string(), "--scenario", scenario, "--out", (dir_ / "cut.json").string()},
      (dir_ / "cut.txt").string());
  EXPECT_EQ(cut_report.wait(30.0), 3) << cut_report.output();
  const nlohmann::json c = readJson(dir_ / "cut.json");
  EXPECT_FALSE(c["passed"].get<bool>());
  EXPECT_GT(c["ticks_outside_truth"].get<int>(), 500);
  EXPECT_THAT(c["failures"].dump(), HasSubstr("outside")) << c["failures"].dump();
  // The figures, for the note (not asserted: they are this machine's).
  std::cout << "rehearsal timing: " << run["timing"].dump()
            << "\nrealtime: " << run["realtime"].dump() << "\n";
  RecordProperty("tick_lateness_ms_p99",
                 std::to_string(run["timing"]["tick_lateness_ms_p99"].get<double>()));
  RecordProperty("deadline_miss_ratio",
                 std::to_string(run["timing"]["deadline_miss_ratio"].get<double>()));
}

TEST_F(FieldRehearsal, SigkillMidManeuverPutsTheMachineInItsSafeStateWithin50ms) {
  auto sim = startEcuSim(kAssets + "/scenarios/drive_over_bump.yaml", 30.0);
  test::Subprocess field(fieldArgs({"--maneuver", "drive_over_bump", "--yes"}),
                         (dir_ / "field.txt").string());
  ASSERT_TRUE(field.waitForOutput("running", 30.0)) << field.output();
  std::this_thread::sleep_for(std::chrono::seconds(4));  // mid-drive
  field.signal(SIGKILL);
  EXPECT_EQ(field.wait(5.0), 128 + SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  sim->signal(SIGINT);
  ASSERT_EQ(sim->wait(20.0), 0) << sim->output();
  const nlohmann::json ecu = readJson(dir_ / "sim" / "ecu.json");
  ASSERT_GE(ecu["events"].size(), 2u) << ecu.dump(2);
  EXPECT_EQ(ecu["events"][0]["state"], "operational");
  const nlohmann::json& last = ecu["events"].back();
  EXPECT_EQ(last["state"], "safe_state");
  EXPECT_LE(last["after_last_valid_command_ms"].get<double>(), 50.0);
  EXPECT_EQ(ecu["final_state"], "safe_state");
  // What the killed run had logged is on disk, up to a fraction of a second before the kill.
  const auto log = lines(dir_ / "field" / "log.csv");
  EXPECT_GT(log.size(), 300u);
}

TEST_F(FieldRehearsal, SigintMidManeuverIsAControlledStopWithCompleteLogs) {
  auto sim = startEcuSim(kAssets + "/scenarios/drive_over_bump.yaml", 30.0);
  test::Subprocess field(
      fieldArgs({"--maneuver", "drive_over_bump", "--yes", "--stop-hold", "0.5"}),
      (dir_ / "field.txt").string());
  ASSERT_TRUE(field.waitForOutput("running", 30.0)) << field.output();
  std::this_thread::sleep_for(std::chrono::seconds(4));
  field.signal(SIGINT);
  EXPECT_EQ(field.wait(10.0), 10) << field.output();            // operator stop
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the machine-side watchdog's turn
  sim->signal(SIGINT);
  ASSERT_EQ(sim->wait(20.0), 0) << sim->output();

  const nlohmann::json run = readJson(dir_ / "field" / "run.json");
  EXPECT_EQ(run["stop_reason"], "operator_stop");
  EXPECT_EQ(run["exit_code"], 10);
  EXPECT_FALSE(run.contains("running"));
  const double stopped = run["stopped_at_s"].get<double>();
  EXPECT_GT(stopped, 3.0);
  EXPECT_LT(stopped, 10.0);
  // log.csv: every row complete, the maneuver's rows then 50 hold rows (0.5 s at 100 Hz).
  const auto log = lines(dir_ / "field" / "log.csv");
  ASSERT_GT(log.size(), 100u);
  const size_t columns = static_cast<size_t>(std::count(log[0].begin(), log[0].end(), ',')) + 1;
  const int hold_col = [&] {
    std::stringstream h(log[0]);
    std::string c;
    for (int i = 0; std::getline(h, c, ','); ++i)
      if (c == "hold") return i;
    return -1;
  }();
  ASSERT_GE(hold_col, 0);
  int holds = 0;
  for (size_t i = 1; i < log.size(); ++i) {
    ASSERT_EQ(static_cast<size_t>(std::count(log[i].begin(), log[i].end(), ',')) + 1, columns)
        << "line " << i + 1;
    std::stringstream s(log[i]);
    std::string c;
    for (int k = 0; k <= hold_col; ++k) std::getline(s, c, ',');
    if (c == "1")
      ++holds;
    else
      EXPECT_EQ(holds, 0) << "a maneuver row after the stop began, line " << i + 1;
  }
  EXPECT_EQ(holds, 50);
  EXPECT_EQ(static_cast<long>(log.size()) - 1, run["log"]["rows"].get<long>());
  // can.log: every line a candump frame.
  const auto can = lines(dir_ / "field" / "can.log");
  EXPECT_EQ(static_cast<long>(can.size()), run["log"]["can_frames"].get<long>());
  ASSERT_GT(can.size(), 1000u);
  can::Frame f;
  for (size_t i = 0; i < can.size(); i += 97)
    EXPECT_TRUE(can::parseCandumpLine(can[i], f)) << can[i];
  // The machine held the stop, then went to its safe state once the commands ended.
  const nlohmann::json ecu = readJson(dir_ / "sim" / "ecu.json");
  EXPECT_EQ(ecu["final_state"], "safe_state");
  ASSERT_FALSE(ecu["events"].empty());
  EXPECT_LE(ecu["events"].back()["after_last_valid_command_ms"].get<double>(), 50.0);
}

TEST_F(FieldRehearsal, TheOperatorsEstopStopsTheManeuverWithItsExitCode) {
  auto sim =
      startEcuSim(kAssets + "/scenarios/drive_over_bump.yaml", 30.0, {"--fault", "estop-at:2.0"});
  test::Subprocess field(fieldArgs({"--maneuver", "drive_over_bump", "--yes", "--preflight", "1"}),
                         (dir_ / "field.txt").string());
  EXPECT_EQ(field.wait(30.0), 11) << field.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  sim->signal(SIGINT);
  ASSERT_EQ(sim->wait(20.0), 0) << sim->output();
  const nlohmann::json run = readJson(dir_ / "field" / "run.json");
  EXPECT_EQ(run["stop_reason"], "estop");
  // Within a few ticks of the press (2 s after arming, which is the maneuver's first tick).
  EXPECT_NEAR(run["stopped_at_s"].get<double>(), 2.0, 0.1);
  EXPECT_EQ(readJson(dir_ / "sim" / "ecu.json")["final_state"], "safe_state");
}

TEST_F(FieldRehearsal, DryRunSendsNoCommandAndLogsThem) {
  auto sim = startEcuSim(kAssets + "/scenarios/stand_flat.yaml", 20.0);
  test::Subprocess field(
      fieldArgs({"--maneuver", standScenario(2.0), "--yes", "--dry-run", "--preflight", "1"}),
      (dir_ / "field.txt").string());
  ASSERT_EQ(field.wait(30.0), 0) << field.output();
  sim->signal(SIGINT);
  ASSERT_EQ(sim->wait(20.0), 0) << sim->output();
  const nlohmann::json run = readJson(dir_ / "field" / "run.json");
  EXPECT_TRUE(run["dry_run"].get<bool>());
  EXPECT_FALSE(run["moved"].get<bool>());
  // The ECUs never heard a command: never armed, never operational.
  const nlohmann::json ecu = readJson(dir_ / "sim" / "ecu.json");
  EXPECT_EQ(ecu["final_state"], "safe_state");
  EXPECT_TRUE(ecu["events"].empty()) << ecu["events"].dump();
  // …but can.log holds the command frames the loop would have sent, every tick.
  const model::Model model =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const can::MessageSet set(model);
  int commands = 0;
  can::Frame f;
  for (const std::string& l : lines(dir_ / "field" / "can.log")) {
    ASSERT_TRUE(can::parseCandumpLine(l, f)) << l;
    const can::Message* m = set.find(f.id);
    if (m && m->direction == can::Direction::kToMachine && m->name.rfind("command_", 0) == 0)
      ++commands;
  }
  EXPECT_GE(commands, 200);  // 2 s at 100 Hz, at least one command frame a tick
}

TEST_F(FieldRehearsal, PreflightRefusesWhenNoEcuAnswers) {
  test::Subprocess field(
      fieldArgs({"--maneuver", "drive_over_bump", "--yes", "--preflight", "0.5"}),
      (dir_ / "field.txt").string());
  EXPECT_EQ(field.wait(30.0), 4) << field.output();
  EXPECT_THAT(field.output(), HasSubstr("walkex field: NO-GO: ECU heartbeats: ECU node 0x10"));
  EXPECT_FALSE(fs::exists(dir_ / "field" / "log.csv"));  // nothing ran
  EXPECT_EQ(readJson(dir_ / "field" / "run.json")["stop_reason"], "no_go");
}

TEST_F(FieldRehearsal, PreflightRefusesAnEncoderOutOfRange) {
  auto sim = startEcuSim(kAssets + "/scenarios/stand_flat.yaml", 20.0,
                         {"--fault", "encoder-offset:BOOM:3.0"});
  test::Subprocess field(fieldArgs({"--maneuver", "stand_flat", "--yes", "--preflight", "1"}),
                         (dir_ / "field.txt").string());
  EXPECT_EQ(field.wait(30.0), 4) << field.output();
  EXPECT_THAT(field.output(), HasSubstr("walkex field: NO-GO: signals in range: BOOM at"));
  sim->signal(SIGINT);
  EXPECT_EQ(sim->wait(20.0), 0);
  EXPECT_TRUE(readJson(dir_ / "sim" / "ecu.json")["events"].empty());  // never armed
}

TEST_F(FieldRehearsal, PreflightRefusesAPlanThatStartsAMetreFromTheMachine) {
  // A plan from where the twin stands, moved 1 m forward.
  const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  const model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  const Scenario sc = loadScenario(standScenario(2.0));
  const terrain::Terrain terrain =
      terrain::generate(terrain::loadTerrainSpec(sc.terrain_path), sc.seed);
  Eigen::VectorXd q0 = settleStanding(model, terrain).q;
  q0[0] += 1.0;
  fs::create_directories(dir_ / "plan");
  plan::writePlanCsv((dir_ / "plan" / "plan.csv").string(), model,
                     scriptedReference(model, sc, q0));

  auto sim = startEcuSim(kAssets + "/scenarios/stand_flat.yaml", 20.0);
  test::Subprocess field(
      fieldArgs({"--plan", (dir_ / "plan").string(), "--yes", "--preflight", "1"}),
      (dir_ / "field.txt").string());
  EXPECT_EQ(field.wait(30.0), 4) << field.output();
  const std::string out = field.output();
  const std::string key = "walkex field: NO-GO: plan start matches: base ";
  const size_t at = out.find(key);
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_NEAR(std::stod(out.substr(at + key.size())), 1.0, 0.05)
      << out;  // the estimate vs the plan's 1 m
  // The same plan within the tolerance goes: the refusal is the distance, not the plan.
  q0[0] -= 0.9;
  plan::writePlanCsv((dir_ / "plan" / "plan.csv").string(), model,
                     scriptedReference(model, sc, q0));
  test::Subprocess again(
      fieldArgs({"--plan", (dir_ / "plan").string(), "--yes", "--preflight", "1", "--dry-run"}),
      (dir_ / "again.txt").string());
  EXPECT_EQ(again.wait(30.0), 0) << again.output();
  EXPECT_THAT(again.output(), HasSubstr("plan valid"));
  // The same plan with one row's base quaternion zeroed: the pre-flight's no-go names its row.
  const interface::Reference stand = scriptedReference(model, sc, q0);
  std::vector<interface::ReferencePoint> pts;
  for (long k = 0; k < stand.sampleCount(); ++k) pts.push_back(stand.sampleAt(k));
  ASSERT_GT(pts.size(), 100u);  // 2 s at 100 Hz, held points written out
  pts[4].q.segment<4>(3).setZero();
  plan::writePlanCsv((dir_ / "plan" / "plan.csv").string(), model,
                     interface::Reference(0.0, 1.0 / sc.control_rate_hz, pts));
  test::Subprocess bad(
      fieldArgs({"--plan", (dir_ / "plan").string(), "--yes", "--preflight", "1", "--dry-run"}),
      (dir_ / "bad.txt").string());
  EXPECT_EQ(bad.wait(30.0), 4) << bad.output();
  EXPECT_THAT(bad.output(), HasSubstr("walkex field: NO-GO: plan valid: "));
  EXPECT_THAT(bad.output(), HasSubstr("plan.csv:6: base_qx..base_qw: expected a unit quaternion"));
  EXPECT_EQ(readJson(dir_ / "field" / "run.json")["stop_reason"], "no_go");
  sim->signal(SIGINT);
  EXPECT_EQ(sim->wait(20.0), 0);
}

TEST_F(FieldRehearsal, WaitsForTheOperatorAndADeclineEndsIt) {
  auto sim = startEcuSim(kAssets + "/scenarios/stand_flat.yaml", 20.0);
  const fs::path answer = dir_ / "answer.txt";
  std::ofstream(answer) << "no\n";
  test::Subprocess field(fieldArgs({"--maneuver", "stand_flat", "--preflight", "1"}),
                         (dir_ / "field.txt").string(), answer.string());
  EXPECT_EQ(field.wait(30.0), 5) << field.output();
  EXPECT_THAT(field.output(), HasSubstr("type 'yes' to go"));
  EXPECT_THAT(field.output(), HasSubstr("→ GO"));
  EXPECT_FALSE(fs::exists(dir_ / "field" / "log.csv"));
  sim->signal(SIGINT);
  EXPECT_EQ(sim->wait(20.0), 0);
  EXPECT_TRUE(readJson(dir_ / "sim" / "ecu.json")["events"].empty());
}

}  // namespace
}  // namespace walkex::harness
