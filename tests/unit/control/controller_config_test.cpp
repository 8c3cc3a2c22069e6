// controller.yaml: HEAP's file parses; bad files fail on one line naming file, line and field.
#include <algorithm>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/common/config/field.hpp"
#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/control/controller_config.hpp"

namespace walkex::control {
namespace {

using ::testing::HasSubstr;

std::string heapText() { return config::readFileText(defaultControllerPath()); }

std::string errorOf(const std::string& text) {
  try {
    parseControllerConfig(text, "c.yaml");
  } catch (const ConfigError& e) {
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
  EXPECT_GT(c.base.roll_pitch.kp(), 0.0);
}

TEST(ControllerConfig, BadFilesNameTheField) {
  const std::string t = heapText();
  EXPECT_THAT(errorOf(replaced(t, "physics: 1", "physics: 2")),
              HasSubstr("priorities.physics: expected 1"));
  EXPECT_THAT(errorOf(replaced(t, "swing: 4", "swing: 4.5")),
              HasSubstr("priorities.swing: expected a whole number"));
  EXPECT_THAT(errorOf(replaced(t, "friction_coefficient: 0.5", "friction_coefficient: lots")),
              HasSubstr("c.yaml:"));
  EXPECT_THAT(errorOf(replaced(t, "ik:", "ikk:")), HasSubstr("ikk: unknown key"));
  EXPECT_THAT(errorOf(replaced(t, "roll_pitch: {omega: ", "roll_pitch: {omega: -")),
              HasSubstr("base.roll_pitch.omega: expected a number in"));
}

TEST(ControllerConfig, ReferencePaceIsReadAndItsErrorsNameTheField) {
  const ControllerConfig c = loadControllerConfig(defaultControllerPath());
  EXPECT_TRUE(c.reference_pace.enabled);
  EXPECT_GT(c.reference_pace.min_pace, 0.0);
  EXPECT_GT(c.reference_pace.error_span_m, 0.0);
  const std::string t = heapText();
  EXPECT_THAT(errorOf(replaced(t, "  enabled: true", "  enabled: sometimes")),
              HasSubstr("reference_pace.enabled: expected true or false, got 'sometimes'"));
  EXPECT_THAT(errorOf(replaced(t, "min_pace: 0.05", "min_pace: 0")),
              HasSubstr("reference_pace.min_pace: expected a number in"));
  EXPECT_THAT(errorOf(replaced(t, "patience_s:", "patience:")),
              HasSubstr("reference_pace.patience: unknown key"));
  // The swinging legs' lever: read where given, optional (0: only the base is waited for).
  EXPECT_DOUBLE_EQ(c.reference_pace.limb_lever_m, 0.5);
  EXPECT_DOUBLE_EQ(
      parseControllerConfig(replaced(t, "  limb_lever_m: 0.5", "  limb_lever_m: 1.5"), "c.yaml")
          .reference_pace.limb_lever_m,
      1.5);
  EXPECT_DOUBLE_EQ(parseControllerConfig(replaced(t, "  limb_lever_m: 0.5\n", ""), "c.yaml")
                       .reference_pace.limb_lever_m,
                   0.0);
  EXPECT_THAT(errorOf(replaced(t, "  limb_lever_m: 0.5", "  limb_lever_m: -1")),
              HasSubstr("reference_pace.limb_lever_m: expected a number in"));
  // An error across the plan's motion counts beyond across_from_m; without it, never.
  EXPECT_DOUBLE_EQ(c.reference_pace.across_from_m, 0.02);
  EXPECT_EQ(parseControllerConfig(replaced(t, "  across_from_m: 0.02\n", ""), "c.yaml")
                .reference_pace.across_from_m,
            std::numeric_limits<double>::infinity());
  EXPECT_THAT(errorOf(replaced(t, "  across_from_m: 0.02", "  across_from_m: -1")),
              HasSubstr("reference_pace.across_from_m: expected a number in"));
  // The line of the bad field, in the file as it is.
  const auto line =
      1 + std::count(t.begin(), t.begin() + static_cast<long>(t.find("  min_pace:")), '\n');
  EXPECT_THAT(errorOf(replaced(t, "min_pace: 0.05", "min_pace: 0")),
              HasSubstr("c.yaml:" + std::to_string(line)));
  // Without the section the plan keeps its own clock.
  const auto at = t.find("reference_pace:"), end = t.find("\n\n", at);
  EXPECT_FALSE(
      parseControllerConfig(t.substr(0, at) + t.substr(end + 2), "c.yaml").reference_pace.enabled);
}

TEST(ControllerConfig, TheActuatorCompensationsAreReadAndTheirErrorsNameTheField) {
  const ControllerConfig c = loadControllerConfig(defaultControllerPath());
  EXPECT_GT(c.flow_compensation.max_gain, 1.0);
  EXPECT_GT(c.ik.swing_steer_lever_m, 0.0);
  const auto tele =
      std::find_if(c.friction_feedforward.viscous.begin(), c.friction_feedforward.viscous.end(),
                   [](const auto& kv) { return kv.first == "TELE"; });
  ASSERT_NE(tele, c.friction_feedforward.viscous.end());
  EXPECT_DOUBLE_EQ(tele->second, 20000.0);
  const std::string t = heapText();
  EXPECT_THAT(errorOf(replaced(t, "TELE: 20000.0", "TELE: -1")),
              HasSubstr("friction_feedforward.viscous.TELE: expected a number in"));
  EXPECT_THAT(errorOf(replaced(t, "  max_gain: 4.0", "  max_gain: 0.5")),
              HasSubstr("flow_compensation.max_gain: expected a number in"));
  EXPECT_THAT(errorOf(replaced(t, "  max_gain: 4.0", "  max_gain: 4.0\n  min_gain: 1")),
              HasSubstr("flow_compensation.min_gain: unknown key"));
  EXPECT_THAT(errorOf(replaced(t, "swing_steer_lever_m: 0.5", "swing_steer_lever_m: x")),
              HasSubstr("ik.swing_steer_lever_m:"));
  // The body's clearance over the stance wheels: the asset's, and off without the key.
  EXPECT_DOUBLE_EQ(c.base.min_clearance_m, 0.52);
  EXPECT_DOUBLE_EQ(parseControllerConfig(replaced(t, "  min_clearance_m: 0.52", "  #"), "c.yaml")
                       .base.min_clearance_m,
                   0.0);
  EXPECT_THAT(errorOf(replaced(t, "min_clearance_m: 0.52", "min_clearance_m: -1")),
              HasSubstr("base.min_clearance_m: expected a number in"));
  // The wheel loop's freeze while a rim outruns its ground: the asset's, off without the key.
  EXPECT_DOUBLE_EQ(c.wheel_speed.slip_freeze_mps, 0.2);
  EXPECT_DOUBLE_EQ(parseControllerConfig(replaced(t, "  slip_freeze_mps: 0.2", "  #"), "c.yaml")
                       .wheel_speed.slip_freeze_mps,
                   0.0);
  EXPECT_THAT(errorOf(replaced(t, "slip_freeze_mps: 0.2", "slip_freeze_mps: -0.2")),
              HasSubstr("wheel_speed.slip_freeze_mps: expected a number in"));
  // Optional: without them no viscous feed-forward, no flow compensation, no STEER row.
  std::string bare = replaced(t, "  viscous: {", "  #viscous: {");
  const auto at = bare.find("flow_compensation:"), end = bare.find("\n\n", at);
  bare = replaced(bare.substr(0, at) + bare.substr(end + 2), "  swing_steer_lever_m: 0.5", "");
  const ControllerConfig b = parseControllerConfig(bare, "c.yaml");
  EXPECT_TRUE(b.friction_feedforward.viscous.empty());
  EXPECT_DOUBLE_EQ(b.flow_compensation.max_gain, 1.0);
  EXPECT_DOUBLE_EQ(b.ik.swing_steer_lever_m, 0.0);
}

}  // namespace
}  // namespace walkex::control
