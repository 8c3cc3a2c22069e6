// planner.yaml: the asset parses; bad files fail on one line naming the file, line and field.
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/model/errors.hpp"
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
  } catch (const model::ModelError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string t = asset();
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return t.replace(at, from.size(), to);
}

TEST(PlannerConfig, TheAssetParses) {
  const PlannerConfig c = loadPlannerConfig(defaultPlannerPath());
  EXPECT_EQ(c.points_per_interval, 3);
  EXPECT_DOUBLE_EQ(c.stability_margin, 0.3);
  EXPECT_EQ(c.ipopt.hessian, "limited-memory");
  EXPECT_EQ(c.ipopt.limited_memory_aug_solver, "extended");
  EXPECT_EQ(c.ipoptFor(false).limited_memory_aug_solver, "extended");
  EXPECT_EQ(c.ipoptFor(true).limited_memory_aug_solver, "sherman-morrison");
  EXPECT_TRUE(c.self_collision_constraint);
  EXPECT_DOUBLE_EQ(c.self_collision_softness, 0.005);
}

TEST(PlannerConfig, BadFilesNameLineAndField) {
  EXPECT_THAT(errorOf(replaced("points_per_interval: 3", "points_per_interval: 2.5")),
              HasSubstr("transcription.points_per_interval: expected a whole number"));
  EXPECT_THAT(errorOf(replaced("stability_margin_m: 0.3", "stability_margin_m: wide")), HasSubstr("p.yaml:10: limits.stability_margin_m"));
  EXPECT_THAT(errorOf(replaced("mu_strategy: adaptive", "mu_strategy: quick")),
              HasSubstr("ipopt.mu_strategy: expected one of adaptive, monotone, got 'quick'"));
  EXPECT_THAT(errorOf(replaced("arm_effort: 1.0", "arm_efort: 1.0")), HasSubstr("weights.arm_efort: unknown key"));
  EXPECT_THAT(errorOf(replaced("  base_attitude: 100.0", "")), HasSubstr("weights.base_attitude: missing"));
  EXPECT_THAT(errorOf(replaced("self_collision_constraint: true", "self_collision_constraint: maybe")),
              HasSubstr("p.yaml:17: limits.self_collision_constraint: expected true or false, got 'maybe'"));
  EXPECT_THAT(errorOf(replaced("self_collision_softness_m: 0.005", "self_collision_softness_m: 0")),
              HasSubstr("limits.self_collision_softness_m: expected a number in"));
  EXPECT_THAT(errorOf(replaced("min_base_height_m: 0.0", "min_base_height_m: -0.5")),
              HasSubstr("p.yaml:20: limits.min_base_height_m: expected a number in"));
  EXPECT_THAT(errorOf(replaced("step: sherman-morrison", "step: woodbury")),
              HasSubstr("p.yaml:46: ipopt.limited_memory_aug_solver.step: expected sherman-morrison or extended, got 'woodbury'"));
  EXPECT_THAT(errorOf(replaced("{drive: extended, ", "{")), HasSubstr("p.yaml:46: ipopt.limited_memory_aug_solver.drive: expected"));
  EXPECT_THAT(errorOf(replaced("{drive: extended, ", "{driving: extended, ")),
              HasSubstr("ipopt.limited_memory_aug_solver.driving: unknown key"));
}

}  // namespace
}  // namespace walkex::plan
