// controller.yaml: HEAP's file parses; bad files fail on one line naming file, line and field.
#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/control/controller_config.hpp"
#include "walkex/model/detail/yaml_read.hpp"
#include "walkex/model/errors.hpp"

namespace walkex::control {
namespace {

using ::testing::HasSubstr;

std::string heapText() { return model::yaml::readFileText(defaultControllerPath()); }

std::string errorOf(const std::string& text) {
  try {
    parseControllerConfig(text, "c.yaml");
  } catch (const model::ModelError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ControllerConfig, HeapFileIsThePapersTableI) {
  const ControllerConfig c = loadControllerConfig(defaultControllerPath());
  EXPECT_EQ(c.priorities.physics, 1);
  EXPECT_LT(c.priorities.physics, c.priorities.base_roll_pitch_height);
  EXPECT_LT(c.priorities.base_roll_pitch_height, c.priorities.base_yaw_xy);
  EXPECT_EQ(c.priorities.base_yaw_xy, c.priorities.wheel_xy);
  EXPECT_LT(c.priorities.wheel_xy, c.priorities.swing);
  EXPECT_LT(c.priorities.swing, c.priorities.regularization);
  EXPECT_GT(c.base_roll_pitch.kp(), 0.0);
}

TEST(ControllerConfig, BadFilesNameTheField) {
  const std::string t = heapText();
  EXPECT_THAT(errorOf(replaced(t, "physics: 1", "physics: 2")), HasSubstr("priorities.physics: expected 1"));
  EXPECT_THAT(errorOf(replaced(t, "swing: 4", "swing: 4.5")), HasSubstr("priorities.swing: expected an integer"));
  EXPECT_THAT(errorOf(replaced(t, "friction_coefficient: 0.5", "friction_coefficient: lots")),
              HasSubstr("c.yaml:"));
  EXPECT_THAT(errorOf(replaced(t, "ik:", "ikk:")), HasSubstr("ikk: unknown key"));
  EXPECT_THAT(errorOf(replaced(t, "roll_pitch: {omega: ", "roll_pitch: {omega: -")),
              HasSubstr("base.roll_pitch.omega: expected a number in"));
}

TEST(ControllerConfig, ReferencePaceIsReadAndItsErrorsNameTheField) {
  const ControllerConfig c = loadControllerConfig(defaultControllerPath());
  EXPECT_TRUE(c.pace.enabled);
  EXPECT_GT(c.pace.min_pace, 0.0);
  EXPECT_GT(c.pace.error_span_m, 0.0);
  const std::string t = heapText();
  EXPECT_THAT(errorOf(replaced(t, "  enabled: true", "  enabled: sometimes")),
              HasSubstr("reference_pace.enabled: expected true or false, got 'sometimes'"));
  EXPECT_THAT(errorOf(replaced(t, "min_pace: 0.05", "min_pace: 0")), HasSubstr("reference_pace.min_pace: expected a number in"));
  EXPECT_THAT(errorOf(replaced(t, "patience_s:", "patience:")), HasSubstr("reference_pace.patience: unknown key"));
  // The swinging legs' lever: optional (0, only the base is waited for), read where given.
  EXPECT_DOUBLE_EQ(c.pace.limb_lever_m, 0.0);
  EXPECT_DOUBLE_EQ(parseControllerConfig(replaced(t, "  patience_s: 2.0", "  patience_s: 2.0\n  limb_lever_m: 1.5"), "c.yaml").pace.limb_lever_m, 1.5);
  EXPECT_THAT(errorOf(replaced(t, "  patience_s: 2.0", "  patience_s: 2.0\n  limb_lever_m: -1")),
              HasSubstr("reference_pace.limb_lever_m: expected a number in"));
  // The line of the bad field, in the file as it is.
  const auto line = 1 + std::count(t.begin(), t.begin() + static_cast<long>(t.find("  min_pace:")), '\n');
  EXPECT_THAT(errorOf(replaced(t, "min_pace: 0.05", "min_pace: 0")), HasSubstr("c.yaml:" + std::to_string(line)));
  // Without the section the plan keeps its own clock.
  const auto at = t.find("reference_pace:"), end = t.find("\n\n", at);
  EXPECT_FALSE(parseControllerConfig(t.substr(0, at) + t.substr(end + 2), "c.yaml").pace.enabled);
}

}  // namespace
}  // namespace walkex::control
