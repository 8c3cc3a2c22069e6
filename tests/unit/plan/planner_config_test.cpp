// planner.yaml: the asset parses; bad files fail on one line naming the file, line and field.
#include <algorithm>
#include <cstddef>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/common/config/field.hpp"
#include "walkex/plan/planner.hpp"

namespace walkex::plan {
namespace {

using ::testing::HasSubstr;

std::string asset() {
  std::ifstream in(defaultPlannerPath());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string errorOf(const std::string& text) {
  try {
    parsePlannerConfig(text, "p.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// The maneuvers' lines of Ipopt choices, whole. The asset's are short (both maneuvers solve with
/// the shared section's choices but the drive's hessian_without); the tests write these into it,
/// with per-maneuver keys, so that each can be read and broken.
const std::string kDriveLine = "  drive: {limited_memory_aug_solver: extended, newton_after: 100}";
const std::string kStepLine =
    "  step: {linear_solver: normal-equations, newton_after: 120, newton_regularization: {first: "
    "1.0e-2, increase: 3.0}}";

/// The asset's drive line (stepping's is "  step: {}").
const char* const kAssetDriveLine =
    "  drive:\n"
    "    hessian_without: [support_polygon, self_collision]\n"
    "    mumps_ordering: amd\n"
    "    newton_regularization: {first: 1.0, carry_until: 1.0e-3}\n"
    "    # jacobian_regularization (shared or per maneuver): always, or when-singular (Ipopt's). "
    "The\n"
    "    # crab's first KKT matrix is near singular: without δ_c there MUMPS factors it three "
    "times.\n"
    "    # BM_PlanDriveCrab 128 ms against 133; the step turn's 1.29 s against 1.06, so not "
    "there.\n"
    "    jacobian_regularization: always";

/// The asset with kDriveLine and kStepLine for its maneuvers' lines.
std::string base() {
  std::string t = asset();
  for (const auto& [empty, line] :
       {std::pair{kAssetDriveLine, kDriveLine}, std::pair{"  step: {}", kStepLine}}) {
    const auto at = t.find(empty);
    EXPECT_NE(at, std::string::npos) << empty;
    if (at != std::string::npos) t.replace(at, std::string(empty).size(), line);
  }
  return t;
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string t = base();
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return t.replace(at, from.size(), to);
}

/// The error of the asset with `from` replaced by `to`. It must name the line that held `from`
/// ("p.yaml:N: ", checked here and cut off), so that a test matches the message alone.
std::string errorOnItsLine(const std::string& from, const std::string& to) {
  const std::string t = base();
  const auto at = t.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "not in the asset: " << from;
    return "";
  }
  const std::string line =
      "p.yaml:" +
      std::to_string(1 + std::count(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(at), '\n')) +
      ": ";
  const std::string e = errorOf(replaced(from, to));
  const auto named = e.find(line);
  EXPECT_NE(named, std::string::npos) << "expected " << line << "in: " << e;
  return named == std::string::npos ? e : e.substr(named + line.size());
}

TEST(PlannerConfig, TheAssetParses) {
  const PlannerConfig c = loadPlannerConfig(defaultPlannerPath());
  EXPECT_EQ(c.transcription.points_per_interval,
            2);  // nodes and midpoints (docs/plan-decisions.md)
  EXPECT_DOUBLE_EQ(c.transcription.intervals_per_s, 1.5);
  EXPECT_DOUBLE_EQ(c.limits.stability_margin_m, 0.3);
  EXPECT_EQ(c.ipopt.hessian, "exact");
  const nlp::IpoptOptions drive = c.ipoptFor(false), step = c.ipoptFor(true);
  EXPECT_EQ(drive.hessian_without,
            (std::vector<std::string>{"support_polygon", "self_collision"}));  // inactive in drives
  EXPECT_TRUE(step.hessian_without.empty());
  EXPECT_TRUE(drive.hessian_multiplier_floors.empty());
  EXPECT_TRUE(step.hessian_multiplier_floors.empty());
  EXPECT_EQ(drive.mumps_ordering, "amd");  // faster on the drive's KKT matrix, slower on stepping's
  EXPECT_EQ(step.mumps_ordering, "auto");
  EXPECT_EQ(drive.min_refinement_steps, 0);  // shared: Ipopt's 1 refined every solve
  EXPECT_EQ(step.min_refinement_steps, 0);
  EXPECT_EQ(drive.jacobian_regularization, "always");
  EXPECT_EQ(step.jacobian_regularization, "when-singular");
  for (const nlp::IpoptOptions* o : {&drive, &step}) {  // the rest the shared section's
    EXPECT_EQ(o->hessian, "exact");
    EXPECT_EQ(o->linear_solver, "mumps");
    EXPECT_EQ(o->newton_after, 0);
    EXPECT_EQ(o->limited_memory_aug_solver, "sherman-morrison");  // Ipopt's defaults
    EXPECT_EQ(o->mu_oracle, "quality-function");
    EXPECT_EQ(o->alpha_for_y, "primal");
    EXPECT_EQ(o->hessian_perturbation_increase, 0.0);  // Ipopt's inertia correction's factors
  }
  EXPECT_DOUBLE_EQ(drive.hessian_perturbation_first,
                   1.0);  // the crab's first regularized step needs ~1
  EXPECT_DOUBLE_EQ(drive.hessian_regularization_carry_until, 1e-3);
  EXPECT_EQ(step.hessian_perturbation_first, 0.0);  // Ipopt's
  EXPECT_EQ(step.hessian_regularization_carry_until, 0.0);
  EXPECT_EQ(drive.tolerance, step.tolerance);
  EXPECT_TRUE(c.limits.self_collision_constraint);
  EXPECT_DOUBLE_EQ(c.limits.self_collision_softness_m, 0.005);
  EXPECT_EQ(c.weights.wheel_rolling_step,
            0.0);  // the stepping costs are off (docs/plan-decisions.md)
  EXPECT_EQ(c.weights.base_height_step, 0.0);
  EXPECT_FALSE(c.transcription.joint_limit_rows_at_nodes.drive);
  EXPECT_TRUE(c.transcription.joint_limit_rows_at_nodes.step);
  EXPECT_DOUBLE_EQ(drive.hessian_multiplier_floor, 1e-3);
  EXPECT_DOUBLE_EQ(step.warm_start_mu, 1e-6);
  EXPECT_DOUBLE_EQ(step.warm_start_push, 1e-8);
  // The per-maneuver lines the other tests write in are read as written.
  const PlannerConfig w = parsePlannerConfig(base(), "p.yaml");
  EXPECT_EQ(w.ipoptFor(false).limited_memory_aug_solver, "extended");
  EXPECT_EQ(w.ipoptFor(false).newton_after, 100);
  EXPECT_EQ(w.ipoptFor(true).newton_after, 120);
  EXPECT_EQ(w.ipoptFor(true).linear_solver, "normal-equations");
  EXPECT_DOUBLE_EQ(w.ipoptFor(true).hessian_perturbation_first, 1e-2);
  EXPECT_DOUBLE_EQ(w.ipoptFor(true).hessian_perturbation_increase, 3.0);
  EXPECT_EQ(w.ipoptFor(false).hessian_perturbation_first, 0.0);
  EXPECT_TRUE(w.ipoptFor(false).hessian_without.empty());
}

TEST(PlannerConfig, HessianWithoutNamesConstraintSetsPerManeuverOrShared) {
  const PlannerConfig c = parsePlannerConfig(
      replaced(kStepLine, "  step: {hessian_without: [self_collision, shovel_speed]}"), "p.yaml");
  EXPECT_EQ(c.ipoptFor(true).hessian_without,
            (std::vector<std::string>{"self_collision", "shovel_speed"}));
  const PlannerConfig shared = parsePlannerConfig(
      replaced("  warm_start_mu:", "  hessian_without: [joint_limits]\n  warm_start_mu:"),
      "p.yaml");
  EXPECT_EQ(shared.ipoptFor(false).hessian_without, std::vector<std::string>{"joint_limits"});
  EXPECT_EQ(shared.ipoptFor(true).hessian_without, (std::vector<std::string>{"joint_limits"}));
  EXPECT_THAT(
      errorOnItsLine(kStepLine, "  step: {hessian_without: [support_polygons]}"),
      HasSubstr("ipopt.step.hessian_without[0]: expected one of wheel_contact, wheel_rolling, "
                "support_polygon, "
                "base_clearance, shovel_speed, joint_limits, self_collision, body_clearance, got "
                "'support_polygons'"));
  EXPECT_THAT(errorOnItsLine(kStepLine, "  step: {hessian_without: support_polygon}"),
              HasSubstr("ipopt.step.hessian_without: expected a list"));
  EXPECT_THAT(errorOnItsLine(kStepLine, "  step: {hessian_without: [side_slip]}"),
              HasSubstr("got 'side_slip'"));
}

TEST(PlannerConfig, TheJacobianRegularizationIsAWordPerManeuverOrShared) {
  const PlannerConfig c = parsePlannerConfig(
      replaced(kStepLine, "  step: {jacobian_regularization: always}"), "p.yaml");
  EXPECT_EQ(c.ipoptFor(true).jacobian_regularization, "always");
  EXPECT_EQ(c.ipoptFor(false).jacobian_regularization, "when-singular");
  const PlannerConfig shared = parsePlannerConfig(
      replaced("  warm_start_mu:", "  jacobian_regularization: always\n  warm_start_mu:"),
      "p.yaml");
  EXPECT_EQ(shared.ipoptFor(false).jacobian_regularization, "always");
  EXPECT_THAT(errorOnItsLine(kStepLine, "  step: {jacobian_regularization: sometimes}"),
              HasSubstr("ipopt.step.jacobian_regularization: expected one of always, "
                        "when-singular, got 'sometimes'"));
}

TEST(PlannerConfig, TheMumpsOrderingIsAWordPerManeuverOrShared) {
  const PlannerConfig c =
      parsePlannerConfig(replaced(kStepLine, "  step: {mumps_ordering: qamd}"), "p.yaml");
  EXPECT_EQ(c.ipoptFor(true).mumps_ordering, "qamd");
  EXPECT_EQ(c.ipoptFor(false).mumps_ordering, "auto");  // the test's drive line has none
  const PlannerConfig shared = parsePlannerConfig(
      replaced("  warm_start_mu:", "  mumps_ordering: metis\n  warm_start_mu:"), "p.yaml");
  EXPECT_EQ(shared.ipoptFor(false).mumps_ordering, "metis");
  EXPECT_EQ(shared.ipoptFor(true).mumps_ordering, "metis");
  EXPECT_THAT(errorOnItsLine(kStepLine, "  step: {mumps_ordering: given}"),
              HasSubstr("ipopt.step.mumps_ordering: expected one of amd, amf, scotch, pord, metis, "
                        "qamd, auto, got 'given'"));
}

TEST(PlannerConfig, HessianMultiplierFloorsArePerConstraintSet) {
  const PlannerConfig c = parsePlannerConfig(
      replaced(kStepLine,
               "  step: {hessian_multiplier_floors: {self_collision: 0.5, shovel_speed: 0}}"),
      "p.yaml");
  EXPECT_EQ(c.ipoptFor(true).hessian_multiplier_floors,
            (std::map<std::string, double>{{"self_collision", 0.5}, {"shovel_speed", 0.0}}));
  EXPECT_TRUE(
      c.ipoptFor(false).hessian_multiplier_floors.empty());  // the test's drive line has none
  // Each bad map, and what its line is told.
  for (const auto& [bad, said] : std::vector<std::pair<std::string, std::string>>{
           {"{self_colision: 1}",
            ".self_colision: unknown key (expected one of: wheel_contact, wheel_rolling, "
            "support_polygon, base_clearance, shovel_speed, joint_limits, self_collision, "
            "body_clearance)"},
           {"{self_collision: -1}", ".self_collision: expected a number in"},
           {"[self_collision]", ": expected a map"}})
    EXPECT_THAT(errorOnItsLine(kStepLine, "  step: {hessian_multiplier_floors: " + bad + "}"),
                HasSubstr("ipopt.step.hessian_multiplier_floors" + said))
        << bad;
}

TEST(PlannerConfig, JointLimitRowsAtTheNodesArePerManeuverAndOnWithoutTheKey) {
  const PlannerConfig c =
      parsePlannerConfig(replaced("{drive: false, step: true}", "{step: false}"), "p.yaml");
  EXPECT_TRUE(c.transcription.joint_limit_rows_at_nodes.drive);
  EXPECT_FALSE(c.transcription.joint_limit_rows_at_nodes.step);
  std::string bare = base();
  const auto at = bare.find("  joint_limit_rows_at_nodes:");
  bare.erase(at, bare.find('\n', at) + 1 - at);
  const PlannerConfig d = parsePlannerConfig(bare, "p.yaml");
  EXPECT_TRUE(d.transcription.joint_limit_rows_at_nodes.drive);
  EXPECT_TRUE(d.transcription.joint_limit_rows_at_nodes.step);
  EXPECT_THAT(errorOnItsLine("{drive: false, step: true}", "{drive: no way}"),
              HasSubstr("transcription.joint_limit_rows_at_nodes.drive: expected true or false"));
  EXPECT_THAT(errorOf(replaced("{drive: false, step: true}", "{walk: false}")),
              HasSubstr("transcription.joint_limit_rows_at_nodes.walk: unknown key"));
}

TEST(PlannerConfig, FirstGuessQpStepsArePerManeuverAndNoneWithoutTheKey) {
  const PlannerConfig c = parsePlannerConfig(
      replaced("first_guess_qp_steps: {drive: 0, step: 2}", "first_guess_qp_steps: {drive: 3}"),
      "p.yaml");
  EXPECT_EQ(c.transcription.first_guess_qp_steps.drive, 3);
  EXPECT_EQ(c.transcription.first_guess_qp_steps.step, 0);
  std::string bare = base();
  const auto at = bare.find("  first_guess_qp_steps:");
  bare.erase(at, bare.find('\n', at) + 1 - at);
  const PlannerConfig d = parsePlannerConfig(bare, "p.yaml");
  EXPECT_EQ(d.transcription.first_guess_qp_steps.drive, 0);
  EXPECT_EQ(d.transcription.first_guess_qp_steps.step, 0);
  EXPECT_THAT(errorOf(replaced("{drive: 0, step: 2}", "{drive: 1.5}")),
              HasSubstr("transcription.first_guess_qp_steps.drive: expected a whole number"));
  EXPECT_THAT(
      errorOf(replaced("{drive: 0, step: 2}", "{step: 50}")),
      HasSubstr("transcription.first_guess_qp_steps.step: expected a whole number in [0, 20]"));
  EXPECT_THAT(errorOf(replaced("{drive: 0, step: 2}", "{walk: 1}")),
              HasSubstr("transcription.first_guess_qp_steps.walk: unknown key"));
}

TEST(PlannerConfig, TheQpFirstGuesssMultipliersAreOnWithTheirKeyAndOffWithout) {
  const PlannerConfig c = loadPlannerConfig(defaultPlannerPath());
  ASSERT_TRUE(c.transcription.first_guess_qp_multipliers.has_value());
  EXPECT_DOUBLE_EQ(c.transcription.first_guess_qp_multipliers->mu, 1e-3);
  EXPECT_DOUBLE_EQ(c.transcription.first_guess_qp_multipliers->push, 1e-3);
  const PlannerConfig d =
      parsePlannerConfig(replaced("{mu: 1.0e-3, push: 1.0e-3}", "{push: 0.01}"), "p.yaml");
  ASSERT_TRUE(d.transcription.first_guess_qp_multipliers.has_value());
  EXPECT_DOUBLE_EQ(d.transcription.first_guess_qp_multipliers->mu, 1e-3);  // the default
  EXPECT_DOUBLE_EQ(d.transcription.first_guess_qp_multipliers->push, 0.01);
  std::string bare = base();
  const auto at = bare.find("  first_guess_qp_multipliers:");
  bare.erase(at, bare.find('\n', at) + 1 - at);
  EXPECT_FALSE(
      parsePlannerConfig(bare, "p.yaml").transcription.first_guess_qp_multipliers.has_value());
  EXPECT_THAT(errorOnItsLine("{mu: 1.0e-3, push: 1.0e-3}", "{mu: 0, push: 1.0e-3}"),
              HasSubstr("transcription.first_guess_qp_multipliers.mu: expected a number in"));
  EXPECT_THAT(errorOnItsLine("{mu: 1.0e-3, push: 1.0e-3}", "{mu: 1.0e-3, pull: 1.0e-3}"),
              HasSubstr("transcription.first_guess_qp_multipliers.pull: unknown key"));
  EXPECT_THAT(errorOnItsLine("first_guess_qp_multipliers: {mu: 1.0e-3, push: 1.0e-3}",
                             "first_guess_qp_multipliers: yes"),
              HasSubstr("transcription.first_guess_qp_multipliers: expected a map"));
}

TEST(PlannerConfig, TheSteppingCostsAreReadAndOffWithoutTheirKeys) {
  std::string text = replaced("wheel_rolling_step: 0.0", "wheel_rolling_step: 0.3");
  text.replace(text.find("base_height_step: 0.0"), 21, "base_height_step: 2.5");
  const PlannerConfig c = parsePlannerConfig(text, "p.yaml");
  EXPECT_DOUBLE_EQ(c.weights.wheel_rolling_step, 0.3);
  EXPECT_DOUBLE_EQ(c.weights.base_height_step, 2.5);
  std::string bare = base();
  for (const char* key : {"  wheel_rolling_step:", "  base_height_step:"}) {
    const auto at = bare.find(key);
    bare.erase(at, bare.find('\n', at) + 1 - at);
  }
  const PlannerConfig d = parsePlannerConfig(bare, "p.yaml");
  EXPECT_EQ(d.weights.wheel_rolling_step, 0.0);
  EXPECT_EQ(d.weights.base_height_step, 0.0);
}

TEST(PlannerConfig, AnAlgorithmChoiceInTheSharedSectionHoldsForBothManeuversUnlessOneSetsItsOwn) {
  const PlannerConfig c = parsePlannerConfig(
      replaced("  drive: {limited_memory_aug_solver: extended, newton_after: 100}",
               "  mu_oracle: probing\n  newton_after: 7\n  drive: {limited_memory_aug_solver: "
               "extended, mu_oracle: loqo}"),
      "p.yaml");
  EXPECT_EQ(c.ipoptFor(true).mu_oracle, "probing");
  EXPECT_EQ(c.ipoptFor(false).mu_oracle, "loqo");
  EXPECT_EQ(c.ipoptFor(false).limited_memory_aug_solver, "extended");
  EXPECT_EQ(c.ipoptFor(true).limited_memory_aug_solver, "sherman-morrison");
  // The Newton finish: the drive's from the shared section now, stepping's its own.
  EXPECT_EQ(c.ipoptFor(false).newton_after, 7);
  EXPECT_EQ(c.ipoptFor(true).newton_after, 120);
  // The linear solver too: the shared section's (MUMPS) unless a maneuver names its own, as
  // stepping names ours.
  EXPECT_EQ(c.ipoptFor(true).linear_solver, "normal-equations");
  EXPECT_EQ(c.ipoptFor(false).linear_solver, "mumps");
  const PlannerConfig m = parsePlannerConfig(replaced(kStepLine, "  step: {}"), "p.yaml");
  EXPECT_EQ(m.ipoptFor(true).linear_solver, "mumps");
  const PlannerConfig n = parsePlannerConfig(
      replaced("  linear_solver: mumps ", "  linear_solver: normal-equations "), "p.yaml");
  EXPECT_EQ(n.ipoptFor(false).linear_solver, "normal-equations");
}

TEST(PlannerConfig, BadFilesNameLineAndField) {
  EXPECT_THAT(errorOf(replaced("points_per_interval: 2", "points_per_interval: 2.5")),
              HasSubstr("transcription.points_per_interval: expected a whole number"));
  EXPECT_THAT(errorOnItsLine("stability_margin_m: 0.3", "stability_margin_m: wide"),
              HasSubstr("limits.stability_margin_m"));
  EXPECT_THAT(errorOf(replaced("mu_strategy: adaptive", "mu_strategy: quick")),
              HasSubstr("ipopt.mu_strategy: expected one of adaptive, monotone, got 'quick'"));
  EXPECT_THAT(errorOf(replaced("arm_effort: 1.0", "arm_efort: 1.0")),
              HasSubstr("weights.arm_efort: unknown key"));
  EXPECT_THAT(errorOf(replaced("  base_attitude: 100.0", "")),
              HasSubstr("weights.base_attitude: missing"));
  EXPECT_THAT(errorOnItsLine("wheel_rolling_step: 0.0", "wheel_rolling_step: -1"),
              HasSubstr("weights.wheel_rolling_step: expected a number in"));
  EXPECT_THAT(errorOf(replaced("base_height_step: 0.0", "base_height_step: high")),
              HasSubstr("weights.base_height_step"));
  EXPECT_THAT(errorOnItsLine("self_collision_constraint: true", "self_collision_constraint: maybe"),
              HasSubstr("limits.self_collision_constraint: expected true or false, got 'maybe'"));
  EXPECT_THAT(errorOf(replaced("self_collision_softness_m: 0.005", "self_collision_softness_m: 0")),
              HasSubstr("limits.self_collision_softness_m: expected a number in"));
  EXPECT_THAT(errorOnItsLine("min_base_height_m: 0.0", "min_base_height_m: -0.5"),
              HasSubstr("limits.min_base_height_m: expected a number in"));
  EXPECT_THAT(
      errorOnItsLine("{limited_memory_aug_solver: extended, newton_after: 100}",
                     "{limited_memory_aug_solver: extended, mu_oracle: fast}"),
      HasSubstr(
          "ipopt.drive.mu_oracle: expected one of quality-function, loqo, probing, got 'fast'"));
  EXPECT_THAT(errorOnItsLine("{limited_memory_aug_solver: extended, newton_after: 100}",
                             "{limited_memory_aug_solver: woodbury}"),
              HasSubstr("ipopt.drive.limited_memory_aug_solver: expected one of sherman-morrison, "
                        "extended, got 'woodbury'"));
  EXPECT_THAT(errorOnItsLine(kStepLine, "  step: {alpha_for_y: most}"),
              HasSubstr("ipopt.step.alpha_for_y: expected one of primal, full,"));
  EXPECT_THAT(
      errorOnItsLine(kStepLine, "  step: {linear_solver: ma27}"),
      HasSubstr("ipopt.step.linear_solver: expected one of mumps, normal-equations, got 'ma27'"));
  EXPECT_THAT(errorOnItsLine(kStepLine, "  step: {tol: 1.0}"),
              HasSubstr("ipopt.step.tol: unknown key"));
  EXPECT_THAT(errorOf(replaced(kStepLine, "  step: extended")),
              HasSubstr("ipopt.step: expected a map"));
  EXPECT_THAT(errorOnItsLine("newton_after: 120,", "newton_after: 1.5,"),
              HasSubstr("ipopt.step.newton_after: expected a whole number"));
  EXPECT_THAT(errorOnItsLine("hessian_multiplier_floor: 1.0e-3", "hessian_multiplier_floor: -1"),
              HasSubstr("ipopt.hessian_multiplier_floor: expected a number in"));
  EXPECT_THAT(errorOnItsLine("warm_start_mu: 1.0e-6", "warm_start_mu: 0"),
              HasSubstr("ipopt.warm_start_mu: expected a number in"));
  EXPECT_THAT(errorOnItsLine("min_refinement_steps: 0", "min_refinement_steps: 0.5"),
              HasSubstr("ipopt.min_refinement_steps"));
  EXPECT_THAT(errorOnItsLine("min_refinement_steps: 0", "min_refinement_steps: -1"),
              HasSubstr("ipopt.min_refinement_steps"));
  EXPECT_THAT(errorOnItsLine("warm_start_push: 1.0e-8", "warm_start_push: far"),
              HasSubstr("ipopt.warm_start_push"));
  // Stepping's Newton regularization, as written in its line, and what each bad one is told.
  for (const auto& [bad, said] : std::vector<std::pair<std::string, std::string>>{
           {"{first: 1.0e-2, increase: 1.0}", ".increase: expected a number in"},
           {"{first: 0, increase: 3.0}", ".first: expected a number in"},
           {"{first: 1.0e-2, factor: 3.0}", ".factor: unknown key"},
           {"3.0", ": expected a map"}})
    EXPECT_THAT(errorOnItsLine("newton_regularization: {first: 1.0e-2, increase: 3.0}",
                               "newton_regularization: " + bad),
                HasSubstr("ipopt.step.newton_regularization" + said))
        << bad;
}

TEST(PlannerConfig, TheNewtonRegularizationIsPerManeuverOverTheSharedOne) {
  const PlannerConfig c = parsePlannerConfig(
      replaced("  warm_start_mu:", "  newton_regularization: {first: 1.0e-3}\n  warm_start_mu:"),
      "p.yaml");
  EXPECT_DOUBLE_EQ(c.ipoptFor(false).hessian_perturbation_first, 1e-3);  // the shared one
  EXPECT_EQ(c.ipoptFor(false).hessian_perturbation_increase, 0.0);
  EXPECT_DOUBLE_EQ(c.ipoptFor(true).hessian_perturbation_first, 1e-2);  // stepping's own
  EXPECT_DOUBLE_EQ(c.ipoptFor(true).hessian_perturbation_increase, 3.0);
  // The carry: shared, or one maneuver's; not negative.
  const PlannerConfig shared = parsePlannerConfig(
      replaced("  warm_start_mu:",
               "  newton_regularization: {carry_until: 1.0e-2}\n  warm_start_mu:"),
      "p.yaml");
  EXPECT_DOUBLE_EQ(shared.ipoptFor(false).hessian_regularization_carry_until, 1e-2);
  EXPECT_DOUBLE_EQ(shared.ipoptFor(true).hessian_regularization_carry_until, 1e-2);
  const PlannerConfig own =
      parsePlannerConfig(replaced("newton_regularization: {first: 1.0e-2, increase: 3.0}",
                                  "newton_regularization: {carry_until: 1.0e-3}"),
                         "p.yaml");
  EXPECT_DOUBLE_EQ(own.ipoptFor(true).hessian_regularization_carry_until, 1e-3);
  EXPECT_EQ(own.ipoptFor(false).hessian_regularization_carry_until,
            0.0);  // the test's drive line has none
  EXPECT_THAT(errorOnItsLine("newton_regularization: {first: 1.0e-2, increase: 3.0}",
                             "newton_regularization: {carry_until: -1}"),
              HasSubstr("ipopt.step.newton_regularization.carry_until: expected a number in"));
}

}  // namespace
}  // namespace walkex::plan
