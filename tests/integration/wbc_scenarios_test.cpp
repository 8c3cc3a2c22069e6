// The whole-body controller in closed loop with the twin, on the scenarios and
// thresholds (assets/scenarios/*.yaml hold the same thresholds for `walkex run`).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "walkex/control/estimation/truth_estimator.hpp"
#include "walkex/harness/plan_command.hpp"
#include "walkex/harness/run_command.hpp"
#include "walkex/interface/reference.hpp"

namespace walkex::harness {
namespace {

/// A scenario run; the base state from the two-state filter (the default) unless `estimator` says
/// truth.
nlohmann::json run(const char* scenario, const char* controller, const char* bus = "none",
                   double loss = 0.0, double jitter = 0.0, const char* estimator = "tsif") {
  RunCommand cmd;
  cmd.estimator = estimator;
  cmd.bus = bus;
  cmd.bus_loss = loss;
  cmd.bus_jitter_s = jitter;
  cmd.scenario_path = std::string(WALKEX_ASSETS_DIR) + "/scenarios/" + scenario + ".yaml";
  cmd.controller = controller;
  cmd.out_dir = (std::filesystem::temp_directory_path() /
                 ("walkex_it_" + std::string(scenario) + "_" + controller + "_" + bus + "_" +
                  estimator + "_" + std::to_string(getpid())))
                    .string();
  nlohmann::json r = runScenario(cmd);
  std::filesystem::remove_all(cmd.out_dir);
  return r;
}

TEST(WbcOnTwin, StandFlatHoldsStillAndLevelForAMinute) {
  const auto r = run("stand_flat", "wbc");
  const auto& m = r.at("metrics");
  EXPECT_LT(m.at("base_drift_m").get<double>(), 0.01);
  EXPECT_LT(m.at("base_roll_max_deg").get<double>(), 0.2);
  EXPECT_LT(m.at("base_pitch_max_deg").get<double>(), 0.2);
  EXPECT_TRUE(r.at("passed").get<bool>()) << r.at("failures").dump();
  RecordProperty("controller_tick_ms_median",
                 std::to_string(m.at("controller_tick_ms_median").get<double>()));
}

TEST(WbcOnTwin, PostureSineTrackedWithin10PercentOfTheAmplitude) {
  // ±0.1 m height and ±3° roll and pitch at 0.1 Hz.
  const auto r = run("posture_sine", "wbc");
  const auto& m = r.at("metrics");
  EXPECT_LT(m.at("base_height_err_rms_m").get<double>(), 0.1 * 0.1);
  EXPECT_LT(m.at("base_roll_err_rms_deg").get<double>(), 0.1 * 3.0);
  EXPECT_LT(m.at("base_pitch_err_rms_deg").get<double>(), 0.1 * 3.0);
  EXPECT_GT(m.at("base_roll_max_deg").get<double>(), 2.5);  // it did move
}

TEST(WbcOnTwin, DriveStraightFlatEndsWithin5cm) {
  const auto r = run("drive_straight_flat", "wbc");
  const auto& m = r.at("metrics");
  EXPECT_LT(m.at("base_xy_err_final_m").get<double>(), 0.05);
  EXPECT_LT(m.at("lateral_slip_ratio_max").get<double>(), 0.02);
  EXPECT_GT(m.at("base_drift_m").get<double>(), 4.9);  // it did drive the 5 m
  EXPECT_FALSE(m.at("fell").get<bool>());
}

TEST(WbcOnTwin, DriveOverBumpKeepsTheBaseLevelAndBeatsJointPd) {
  const auto wbc = run("drive_over_bump", "wbc");
  const auto pd = run("drive_over_bump", "joint-pd");
  const auto& m = wbc.at("metrics");
  EXPECT_LT(m.at("base_roll_max_deg").get<double>(), 2.0);
  EXPECT_LT(m.at("base_pitch_max_deg").get<double>(), 2.0);
  EXPECT_LT(m.at("base_height_err_rms_m").get<double>(), 0.03);
  // The LF leg gives up its own height: its HFE moves over the bump.
  EXPECT_GT(m.at("lf_hfe_range_rad").get<double>(), 0.05);
  const double wbc_err = m.at("base_attitude_err_max_deg").get<double>();
  const double pd_err = pd.at("metrics").at("base_attitude_err_max_deg").get<double>();
  EXPECT_LT(2.0 * wbc_err, pd_err) << "wbc " << wbc_err << "°, joint-pd " << pd_err << "°";
  RecordProperty("wbc_attitude_err_max_deg", std::to_string(wbc_err));
  RecordProperty("joint_pd_attitude_err_max_deg", std::to_string(pd_err));
}

TEST(WbcOnTwin, StandsAMinuteOnA15DegreeSlopeWithinACentimetre) {
  // The goal. It takes the machine handed over holding itself (the soil shear and the
  // wheel drives' oil of the settling), the ground's forces where they act (r sin 15° up the
  // slope from below the hubs, not under them: with them under, the height and pitch integrals
  // wound up against the mismatch until a wheel unloaded) and a standing reference that does
  // not ask for the legs' give back (docs/wbc.md, "Standing on a slope"). Before: 8.7 cm.
  const auto r = run("stand_slope_15deg", "wbc");
  const auto& m = r.at("metrics");
  EXPECT_LT(m.at("base_drift_m").get<double>(), 0.01);
  EXPECT_LT(m.at("base_attitude_err_max_deg").get<double>(), 1.0);
  EXPECT_TRUE(r.at("passed").get<bool>()) << r.at("failures").dump();
  RecordProperty("base_drift_m", std::to_string(m.at("base_drift_m").get<double>()));
}

TEST(JointPdOnTwin, TheBaselineWalksTheSteppingPlansWithoutTipping) {
  // The baseline without whole-body control, on the flat-ground stepping plans: it must finish
  // them on its wheels for the comparison with the WBC to mean something. At the arm's gains on
  // the legs (20 rad/s, ζ 1) both tipped the machine over (docs/wbc.md, "The joint-pd baseline").
  for (const char* s : {"plan_step_turn30", "plan_step_sideways"}) {
    const auto r = run(s, "joint-pd");
    const auto& m = r.at("metrics");
    EXPECT_FALSE(m.at("fell").get<bool>()) << s;
    EXPECT_FALSE(m.at("body_contact").get<bool>()) << s;
    EXPECT_TRUE(m.at("reference_finished").get<bool>()) << s;
    EXPECT_LT(m.at("base_attitude_err_max_deg").get<double>(), 10.0) << s;
    RecordProperty(std::string(s) + "_joint_pd_attitude_err_max_deg",
                   std::to_string(m.at("base_attitude_err_max_deg").get<double>()));
  }
}

TEST(WbcOnTwin, DriveMudBumpKeepsTheBaseLevelInTheSoft) {
  const auto r = run("drive_mud_bump", "wbc");
  const auto& m = r.at("metrics");
  // Far behind its reference after the bump (wheels above 90 % slip in the clay) but still
  // creeping on: not a stall, so not held (the hold asks for no progress; docs/wbc.md).
  EXPECT_EQ(r.at("status"), "completed");
  EXPECT_TRUE(r.at("passed").get<bool>()) << r.at("failures").dump();
  EXPECT_LT(m.at("base_roll_max_deg").get<double>(), 2.0);
  EXPECT_LT(m.at("base_pitch_max_deg").get<double>(), 2.0);
  EXPECT_LT(m.at("base_height_err_rms_m").get<double>(), 0.03);
  EXPECT_FALSE(m.at("fell").get<bool>());
}

TEST(WbcOnTwin, AStallAtAClayStepEndsInAHoldThatTheScenarioAccepts) {
  // The 0.2 m step in clay: the wheels cannot climb it, the reference clock holds where the machine
  // stands (controller.yaml's reference_pace.hold_*), and the scenario accepts the hold.
  RunCommand cmd;
  cmd.scenario_path = std::string(WALKEX_ASSETS_DIR) + "/scenarios/drive_step_0p2_clay.yaml";
  cmd.out_dir =
      (std::filesystem::temp_directory_path() / ("walkex_it_stall_" + std::to_string(getpid())))
          .string();
  cmd.write_log = false;
  cmd.progress = false;
  const nlohmann::json held = runScenario(cmd);
  EXPECT_EQ(held.at("status"), "stalled");
  EXPECT_TRUE(held.at("metrics").at("stalled").get<bool>());
  const double at = held.at("metrics").at("stall_time_s").get<double>();
  EXPECT_GT(at, 1.0);
  EXPECT_LT(at, held.at("duration_s").get<double>());
  EXPECT_TRUE(held.at("passed").get<bool>()) << held.at("failures").dump();
  // Held: no yaw away, no slide (the scenario's own limits).
  EXPECT_LT(held.at("metrics").at("base_yaw_err_max_deg").get<double>(), 5.0);
  EXPECT_LT(held.at("metrics").at("base_across_err_max_m").get<double>(), 0.2);
  // Without accept_stall the same hold is a failure that says so.
  cmd.set = {"accept_stall=false"};
  const nlohmann::json refused = runScenario(cmd);
  EXPECT_EQ(refused.at("status"), "stalled");
  EXPECT_FALSE(refused.at("passed").get<bool>());
  EXPECT_NE(refused.at("failures").dump().find("stalled"), std::string::npos);
  std::filesystem::remove_all(cmd.out_dir);
}

TEST(WbcOnTwin, DriveArcTurnsWithTheWheelsRolling) {
  // Beyond the list: a 12 m-radius left turn, every wheel steered about the centre.
  const auto r = run("drive_arc_flat", "wbc");
  const auto& m = r.at("metrics");
  EXPECT_LT(m.at("base_xy_err_final_m").get<double>(), 0.1);
  EXPECT_LT(m.at("base_yaw_err_rms_deg").get<double>(), 1.0);
  EXPECT_LT(m.at("lateral_slip_ratio_max").get<double>(), 0.05);
}

TEST(WbcOverCan, DriveOverBumpPassesOverTheInProcessBusAndWith5PercentLossAnd20msJitter) {
  // controller → codec → in-process bus (arbitration, bit times) → ECU emulator → twin and back.
  // The transport's transparency, so the base state is the twin-provided one in all three (the
  // filter over the bus has its own test below).
  const auto direct = run("drive_over_bump", "wbc", "none", 0.0, 0.0, "truth");
  const auto bus = run("drive_over_bump", "wbc", "inproc", 0.0, 0.0, "truth");
  const auto faulty =
      run("drive_over_bump", "wbc", "inproc", 0.05, 0.01, "truth");  // delay 0–20 ms, in order
  EXPECT_EQ(bus.at("passed"), direct.at("passed"));
  EXPECT_TRUE(bus.at("passed").get<bool>()) << bus.at("failures").dump();
  EXPECT_TRUE(faulty.at("passed").get<bool>()) << faulty.at("failures").dump();
  EXPECT_GT(faulty.at("bus_frames_dropped").get<int>(), 1000);  // the faults were there
  const auto& a = direct.at("metrics");
  const auto& b = bus.at("metrics");
  // The same tracking within 10 % of the direct run, or within one σ of the base-state noise the
  // controller sees (control::TruthEstimatorOptions: 0.001 rad ≈ 0.06°, 5 mm) where 10 % is less:
  // with the wheels pushed past their valves' dead band the roll maximum is 0.46°, and 10 % of it
  // is below what the controller can resolve.
  const control::TruthEstimatorOptions noise;
  for (const char* key :
       {"base_roll_max_deg", "base_pitch_max_deg", "base_height_err_rms_m",
        "base_attitude_err_max_deg", "base_xy_err_rms_m", "base_yaw_err_rms_deg"}) {
    const bool angle = std::string(key).find("_deg") != std::string::npos;
    const double floor = angle ? noise.orientation_noise * 180.0 / M_PI : noise.position_noise;
    EXPECT_NEAR(b.at(key).get<double>(), a.at(key).get<double>(),
                std::max(0.1 * a.at(key).get<double>(), floor))
        << key;
    RecordProperty(std::string("bus_") + key, std::to_string(b.at(key).get<double>()));
  }
}

TEST(WbcOverCan, CommsCutMidManeuverReachesTheSafeStateWithin50msIn50Of50Trials) {
  // Driving on the twin over the in-process bus, the controller → machine direction is cut for
  // 0.3 s at a seeded moment; the frames sent meanwhile burst out when it ends.
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_cut_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::mt19937 rng(2026);
  int passed = 0;
  for (int trial = 1; trial <= 50; ++trial) {
    const auto scenario = dir / ("cut" + std::to_string(trial) + ".yaml");
    {
      std::ofstream o(scenario);
      o << "terrain: " << WALKEX_ASSETS_DIR << "/terrain/flat_firm.yaml\nseed: " << trial
        << "\nduration_s: 3\n"
        << "reference: {type: drive_straight, speed_mps: 0.5, distance_m: 1.0, acceleration_mps2: "
           "0.5, start_delay_s: 0.5}\n";
    }
    RunCommand cmd;
    cmd.scenario_path = scenario.string();
    cmd.out_dir = (dir / "out").string();
    cmd.bus = "inproc";
    cmd.bus_outage_start_s = std::uniform_real_distribution<double>(1.0, 2.0)(rng);
    cmd.bus_outage_duration_s = 0.3;
    const nlohmann::json r = runScenario(cmd);
    const auto& o = r.at("outage");
    const double delay =
        o.at("ecu_safe_state_at_s").get<double>() - o.at("ecu_last_valid_command_s").get<double>();
    const double safe_at = o.at("ecu_safe_state_at_s").get<double>();
    const bool in_time = delay <= 0.05 + 1e-9 && safe_at > cmd.bus_outage_start_s;
    const bool stale_ignored =
        o.at("stale_frames_ignored").get<int>() > 0;  // the burst came, and was not run
    const bool resumed =
        o.at("ecu_operational_again_at_s").get<double>() > cmd.bus_outage_start_s + 0.3;
    const bool standing = !r.at("metrics").at("fell").get<bool>();
    EXPECT_TRUE(in_time) << "trial " << trial << ": " << delay << " s";
    EXPECT_TRUE(stale_ignored) << "trial " << trial;
    EXPECT_TRUE(resumed) << "trial " << trial;
    EXPECT_TRUE(standing) << "trial " << trial;
    passed += in_time && stale_ignored && resumed && standing;
  }
  EXPECT_EQ(passed, 50);
  std::filesystem::remove_all(dir);
}

TEST(TsifOnTwin, StandFlatWithTheFilterInTheLoop) {
  // The controller on the two-state filter's estimate (the twin's sensors only) for a minute:
  // the estimation thresholds for standing, and the stand still passes.
  RunCommand cmd;
  cmd.scenario_path = std::string(WALKEX_ASSETS_DIR) + "/scenarios/stand_flat.yaml";
  cmd.estimator = "tsif";
  cmd.out_dir =
      (std::filesystem::temp_directory_path() / ("walkex_tsif_" + std::to_string(getpid())))
          .string();
  const nlohmann::json r = runScenario(cmd);
  std::filesystem::remove_all(cmd.out_dir);
  const auto& m = r.at("metrics");
  EXPECT_LT(m.at("est_pos_err_rms_m").get<double>(), 0.02);
  EXPECT_LT(m.at("est_roll_pitch_err_rms_deg").get<double>(), 0.2);
  EXPECT_LT(m.at("est_yaw_err_rms_deg").get<double>(), 0.5);
  EXPECT_LT(m.at("est_vel_err_rms_mps").get<double>(), 0.03);
  EXPECT_TRUE(r.at("passed").get<bool>()) << r.at("failures").dump();
}

void expectEstimationThresholds(const nlohmann::json& m) {  // the issue's, standing and driving
  EXPECT_LT(m.at("est_pos_err_rms_m").get<double>(), 0.02);
  EXPECT_LT(m.at("est_roll_pitch_err_rms_deg").get<double>(), 0.2);
  EXPECT_LT(m.at("est_yaw_err_rms_deg").get<double>(), 0.5);
  EXPECT_LT(m.at("est_vel_err_rms_mps").get<double>(), 0.03);
}

TEST(TsifOnTwin, DriveOverBumpPassesAsWithTheTwinProvidedState) {
  const auto truth = run("drive_over_bump", "wbc", "none", 0.0, 0.0, "truth");
  const auto tsif = run("drive_over_bump", "wbc");
  EXPECT_TRUE(truth.at("passed").get<bool>()) << truth.at("failures").dump();
  EXPECT_TRUE(tsif.at("passed").get<bool>()) << tsif.at("failures").dump();
  expectEstimationThresholds(tsif.at("metrics"));
  for (const char* key : {"est_pos_err_rms_m", "est_roll_pitch_err_rms_deg", "est_yaw_err_rms_deg",
                          "est_vel_err_rms_mps"})
    RecordProperty(key, std::to_string(tsif.at("metrics").at(key).get<double>()));
}

TEST(TsifOnTwin, DriveOverBumpOverTheBusWithLossAndJitter) {
  // The filter fed through the codec and the bus (IMU, antennas, encoders as frames, 5 % lost).
  const auto r = run("drive_over_bump", "wbc", "inproc", 0.05, 0.01);
  EXPECT_TRUE(r.at("passed").get<bool>()) << r.at("failures").dump();
  expectEstimationThresholds(r.at("metrics"));
}

TEST(TsifOnTwin, GnssOutageWhileDrivingAndA2mOutlier) {
  // 5 s without GNSS at 0.5 m/s, then a fix 2 m off: the scenario's limits (drift ≤ 10 cm, the
  // recovery jump within χ²(3) 0.999 of the covariance, the outlier gated).
  const auto r = run("estimator_gnss_faults", "wbc");
  const auto& m = r.at("metrics");
  EXPECT_TRUE(r.at("passed").get<bool>()) << r.at("failures").dump();
  EXPECT_LT(m.at("est_outage_drift_m").get<double>(), 0.10);
  EXPECT_GT(m.at("est_outage_drift_m").get<double>(), 0.0);  // the outage was there
  EXPECT_LT(m.at("est_recovery_jump_chi2").get<double>(), 16.27);
  EXPECT_GE(m.at("est_gnss_rejected").get<int>(), 1);
  EXPECT_LT(m.at("est_outlier_pos_err_m").get<double>(), 0.05);
  RecordProperty("est_outage_drift_m", std::to_string(m.at("est_outage_drift_m").get<double>()));
}

TEST(TsifOnTwin, SixtySecondsOfDrivingStayConsistent) {
  // estimator_arc_60s: the errors within the thresholds, and the NEES of position,
  // attitude and velocity (9 dof) averages near its expectation 9 — neither over- nor
  // under-confident. The per-sample share outside the two-sided 95 % interval is recorded; see
  // docs/estimation.md for why it exceeds 10 % here.
  const auto r = run("estimator_arc_60s", "wbc");
  const auto& m = r.at("metrics");
  expectEstimationThresholds(m);
  EXPECT_GT(m.at("est_nees_mean").get<double>(), 0.75 * 9.0);
  EXPECT_LT(m.at("est_nees_mean").get<double>(), 1.25 * 9.0);
  RecordProperty("est_nees_mean", std::to_string(m.at("est_nees_mean").get<double>()));
  RecordProperty("est_nees_out_of_bounds_ratio",
                 std::to_string(m.at("est_nees_out_of_bounds_ratio").get<double>()));
}

TEST(PlannedOnTwin, CrabDrivePlansAreTrackedWithoutFallingOnFirmGroundAndInMud) {
  // Planned on the map (flat), tracked by the WBC on the filter's estimate: on firm ground and in
  // an unmapped mud patch with a bump, within the goal (x-y RMS < 5 cm, yaw RMS < 2°).
  for (const char* s : {"plan_drive_crab", "plan_drive_crab_mud"}) {
    const auto r = run(s, "wbc");
    const auto& m = r.at("metrics");
    EXPECT_FALSE(m.at("fell").get<bool>()) << s;
    EXPECT_TRUE(r.at("plan").at("converged").get<bool>()) << s;
    EXPECT_LT(m.at("base_yaw_err_rms_deg").get<double>(), 2.0) << s;
    EXPECT_LT(m.at("base_xy_err_rms_m").get<double>(), 0.05) << s;
    EXPECT_TRUE(r.at("passed").get<bool>()) << s << ": " << r.at("failures").dump();
    RecordProperty(std::string(s) + "_base_xy_err_rms_m",
                   std::to_string(m.at("base_xy_err_rms_m").get<double>()));
    RecordProperty(std::string(s) + "_base_yaw_err_rms_deg",
                   std::to_string(m.at("base_yaw_err_rms_deg").get<double>()));
    RecordProperty(std::string(s) + "_plan_solve_time_s",
                   std::to_string(r.at("plan").at("solve_time_s").get<double>()));
  }
}

TEST(PlannedOnTwin, StepTurn30IsTrackedWithoutFallingAndInMudTheClockWaitsForTheBase) {
  // Three legs carry the machine while the fourth steps; the WBC follows the swing hubs. In the
  // clay three wheels cannot push the base at the plan's pace: the reference clock slows the plan
  // while the base is behind (docs/plan-decisions.md), so the run takes longer than the plan, and
  // the base stays near the plan's path (the x-y goal; before the clock 21.6 cm). The
  // figure is the scenario's, seed 1 (3.3 cm); seeds 2 and 3 give 3.3 and 3.6 cm (9.0 and 11.7
  // before the swinging legs were put on their plans, 4.3 and 4.6 before the wheel loop stopped
  // winding up while slipping and the clock waited for a base off to the side:
  // docs/plan-decisions.md, docs/wbc.md). On firm ground the swings land where planned (5.2 cm
  // before, when they landed short; 2.3 cm now). The plans are the Newton finish's from the local
  // QP's first guess (docs/plan-decisions.md).
  for (const char* s : {"plan_step_turn30", "plan_step_turn30_mud"}) {
    const bool mud = std::string(s).ends_with("_mud");
    const auto r = run(s, "wbc");
    const auto& m = r.at("metrics");
    EXPECT_TRUE(r.at("plan").at("converged").get<bool>()) << s;
    EXPECT_FALSE(m.at("fell").get<bool>()) << s;
    EXPECT_LT(m.at("base_yaw_err_rms_deg").get<double>(), 2.0) << s;
    EXPECT_GT(m.at("stability_margin_min_m").get<double>(), 0.0) << s;
    EXPECT_TRUE(m.at("reference_finished").get<bool>()) << s;
    if (mud) {
      EXPECT_GT(m.at("reference_lag_s").get<double>(), 5.0);  // the clock did wait
    }
    // This mud plan (from the local QP's first guess) rocked the body on four spinning wheels
    // while the clock waited, with the roll/pitch integral at 0.5: roll 3.4°, 5.8 cm, 49 GNSS
    // fixes rejected as the estimate sank (until the lock-out release). At 0.25: 0.9°, 3.6 cm, 1.
    if (mud) {
      EXPECT_LT(m.at("base_roll_max_deg").get<double>(), 2.0);
      EXPECT_LT(m.at("est_gnss_rejected").get<int>(), 10);
    }
    EXPECT_LT(m.at("base_xy_err_rms_m").get<double>(), mud ? 0.05 : 0.035) << s;
    RecordProperty(std::string(s) + "_base_xy_err_rms_m",
                   std::to_string(m.at("base_xy_err_rms_m").get<double>()));
    RecordProperty(std::string(s) + "_reference_lag_s",
                   std::to_string(m.at("reference_lag_s").get<double>()));
    RecordProperty(std::string(s) + "_plan_solve_time_s",
                   std::to_string(r.at("plan").at("solve_time_s").get<double>()));
  }
}

TEST(PlannedOnTwin, SidewaysSteppingIsPlannedFromAStoredWarmStartAndTrackedOnFirmGroundAndInMud) {
  // 0.5 m to the left, twice: two rounds of four steps. Planned cold it takes 29 / 41
  // iterations (4.5 / 5.7 s); from the stored converged plans and their multipliers
  // (assets/plan/warm) 0. Then tracked on the twin from the folder `walkex plan` wrote (`walkex
  // run --plan`): 3.25 cm on firm ground, 3.63 cm in mud, seeds 2 and 3 4.09 and 3.64 cm
  // (docs/plan-decisions.md); the floor under the body keeps it off the clay.
  for (const char* s : {"plan_step_sideways", "plan_step_sideways_mud"}) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("walkex_" + std::string(s) + "_" + std::to_string(getpid()));
    PlanCommand plan;
    plan.scenario_path = std::string(WALKEX_ASSETS_DIR) + "/scenarios/" + s + ".yaml";
    plan.warm_dir = std::string(WALKEX_ASSETS_DIR) + "/plan/warm/" + s;
    plan.out_dir = (dir / "plan").string();
    const nlohmann::json p = runPlanCommand(plan);
    ASSERT_TRUE(p.at("converged").get<bool>()) << s << ": " << p.at("status");
    EXPECT_TRUE(p.at("warm_start").at("used").get<bool>())
        << s << ": " << p.at("warm_start").dump();
    EXPECT_TRUE(p.at("warm_start").at("multipliers").get<bool>())
        << s << ": " << p.at("warm_start").dump();
    EXPECT_LT(p.at("max_constraint_violation").get<double>(), 1e-5) << s;
    RecordProperty(std::string(s) + "_plan_iterations",
                   std::to_string(p.at("iterations").get<int>()));
    RecordProperty(std::string(s) + "_plan_solve_time_s",
                   std::to_string(p.at("solve_time_s").get<double>()));
    RunCommand cmd;
    cmd.scenario_path = plan.scenario_path;
    cmd.plan_dir = plan.out_dir;
    cmd.out_dir = (dir / "run").string();
    const nlohmann::json r = runScenario(cmd);
    const auto& m = r.at("metrics");
    EXPECT_FALSE(m.at("fell").get<bool>()) << s;
    EXPECT_TRUE(m.at("reference_finished").get<bool>()) << s;
    EXPECT_LT(m.at("base_xy_err_rms_m").get<double>(), 0.05) << s;
    EXPECT_LT(m.at("base_yaw_err_rms_deg").get<double>(), 2.0) << s;
    EXPECT_GT(m.at("stability_margin_min_m").get<double>(), 0.0) << s;
    EXPECT_TRUE(r.at("passed").get<bool>()) << s << ": " << r.at("failures").dump();
    RecordProperty(std::string(s) + "_base_xy_err_rms_m",
                   std::to_string(m.at("base_xy_err_rms_m").get<double>()));
    RecordProperty(std::string(s) + "_reference_lag_s",
                   std::to_string(m.at("reference_lag_s").get<double>()));
    std::filesystem::remove_all(dir);
  }
}

TEST(WbcOnTwin, SameScenarioAndSeedGiveIdenticalLogsButForTheTimings) {
  // One thread, seeded noise: the closed loop is deterministic. Only the tick/solve-time
  // columns (wall clock) may differ.
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_det_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto scenario = dir / "short.yaml";
  {
    std::ofstream o(scenario);
    o << "terrain: " << WALKEX_ASSETS_DIR << "/terrain/mud_bump.yaml\nseed: 4\nduration_s: 3\n"
      << "reference: {type: drive_straight, speed_mps: 0.5, distance_m: 2.0, acceleration_mps2: "
         "0.5, start_delay_s: 0.5}\n";
  }
  const auto logOf = [&](const char* name) {
    RunCommand cmd;
    cmd.scenario_path = scenario.string();
    cmd.out_dir = (dir / name).string();
    runScenario(cmd);
    std::ifstream in(dir / name / "log.csv");
    std::vector<std::string> rows;
    std::vector<bool> timing;  // per column: a wall-clock figure (tick_us, wbc_us)
    for (std::string line; std::getline(in, line);) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      if (timing.empty())
        for (const auto& c : cells) timing.push_back(c == "tick_us" || c == "wbc_us");
      std::string joined;
      for (size_t i = 0; i < cells.size(); ++i)
        if (i >= timing.size() || !timing[i]) joined += cells[i] + ",";
      rows.push_back(joined);
    }
    return rows;
  };
  const auto a = logOf("a"), b = logOf("b");
  ASSERT_EQ(a.size(), 301u);  // header + 3 s at 100 Hz
  EXPECT_NE(a[0].find("time_s,base_x_m"), std::string::npos);
  EXPECT_EQ(a, b);
  // The wheel–soil columns: the traction never beyond the shear limit the soil carries, and in
  // this mud the drive leans on it.
  const auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  };
  const std::vector<std::string> header = split(a[0]);
  double most = 0.0;  // the largest share of its limit any wheel's traction reached
  for (const char* l : interface::kLegNames) {
    const auto column = [&](const std::string& name) {
      const auto it = std::find(header.begin(), header.end(), name);
      EXPECT_NE(it, header.end()) << name;
      return static_cast<size_t>(it - header.begin());
    };
    const size_t tr = column(std::string("traction_") + l + "_N"),
                 lim = column(std::string("shear_limit_") + l + "_N");
    for (size_t r = 1; r < a.size(); ++r) {
      const std::vector<std::string> cells = split(a[r]);
      const double t = std::stod(cells[tr]), limit = std::stod(cells[lim]);
      EXPECT_LE(std::abs(t), limit * (1.0 + 1e-9) + 1e-6) << l << " at row " << r;
      if (limit > 0.0) most = std::max(most, std::abs(t) / limit);
    }
  }
  RecordProperty("traction_share_of_limit_max", std::to_string(most));
  EXPECT_GT(most, 0.5);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace walkex::harness
