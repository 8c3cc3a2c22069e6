// Terrain specs: the shipped assets parse; bad specs give one-line errors naming file, line and
// field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/common/config/field.hpp"
#include "walkex/terrain/terrain_spec.hpp"

#ifndef WALKEX_ASSETS_DIR
#error "needs WALKEX_ASSETS_DIR"
#endif

namespace walkex::terrain {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

std::string errorOf(const std::string& yaml) {
  try {
    parseTerrainSpec(yaml, "spec.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TerrainSpec, ShippedAssetsParse) {
  for (const char* name : {"flat_firm", "flat_mud", "hills_bumps"}) {
    const TerrainSpec s =
        loadTerrainSpec(std::string(WALKEX_ASSETS_DIR) + "/terrain/" + name + ".yaml");
    EXPECT_GT(s.x_max(), s.x_min()) << name;
    EXPECT_GT(s.resolution, 0.0) << name;
  }
  const TerrainSpec mud =
      loadTerrainSpec(std::string(WALKEX_ASSETS_DIR) + "/terrain/flat_mud.yaml");
  ASSERT_EQ(mud.mudPatches().size(), 2u);
  EXPECT_EQ(mud.mudPatches()[1].shape, SoilPatch::Shape::kPolygon);
  EXPECT_NEAR(mud.mudPatches()[0].soil.n, 0.5, 1e-15);
  EXPECT_NEAR(mud.mudPatches()[0].soil.friction_angle, 13.0 * M_PI / 180.0, 1e-12);
}

TEST(TerrainSpec, UnknownKeyNamesFileLineAndPath) {
  const std::string e = errorOf("resolution: 0.1\nnoise:\n  amplitude: 0.1\n  octave: 3\n");
  EXPECT_THAT(e, AllOf(HasSubstr("spec.yaml:4"), HasSubstr("noise.octave"),
                       HasSubstr("unknown key"), HasSubstr("octaves")));
  EXPECT_THAT(e, Not(HasSubstr("\n")));
}

TEST(TerrainSpec, NegativeResolution) {
  EXPECT_THAT(errorOf("resolution: -0.1\n"),
              AllOf(HasSubstr("spec.yaml:1"), HasSubstr("resolution"),
                    HasSubstr("expected a number in (0, 100]")));
}

TEST(TerrainSpec, NotANumber) {
  EXPECT_THAT(errorOf("resolution: .nan\n"), AllOf(HasSubstr("resolution"), HasSubstr("finite")));
  EXPECT_THAT(errorOf("noise: {amplitude: lots}\n"),
              AllOf(HasSubstr("noise.amplitude"), HasSubstr("expected a number, got 'lots'")));
}

TEST(TerrainSpec, BadShapesAndKinds) {
  EXPECT_THAT(errorOf("base: {shape: cliff}\n"),
              HasSubstr("expected one of flat, slope, hills, got 'cliff'"));
  EXPECT_THAT(
      errorOf("features:\n  - {kind: crater, position: [0, 0]}\n"),
      AllOf(HasSubstr("spec.yaml:2"), HasSubstr("features[0].kind"), HasSubstr("'crater'")));
  EXPECT_THAT(errorOf("mud:\n  - {shape: ellipse, center: [0, 0], semi_axes: [1, 1]}\n"),
              AllOf(HasSubstr("mud[0].soil"), HasSubstr("missing")));
  EXPECT_THAT(errorOf("mud:\n  - {shape: polygon, vertices: [[0, 0], [1, 0]], soil: {}}\n"),
              HasSubstr("at least 3"));
  EXPECT_THAT(errorOf("extent: {x: [5, 1], y: [0, 1]}\n"),
              AllOf(HasSubstr("extent.x"), HasSubstr("min < max")));
  EXPECT_THAT(errorOf("resolution: 0.5\nmap: {resolution: 0.1}\n"),
              AllOf(HasSubstr("spec.yaml:2"), HasSubstr("map.resolution")));
  EXPECT_THAT(errorOf("extent: {x: [0, 10000], y: [0, 10000]}\nresolution: 0.01\n"),
              HasSubstr("at most 25 million cells"));
}

TEST(TerrainSpec, MalformedYaml) {
  EXPECT_THAT(errorOf("noise: {amplitude: [1,\n"),
              AllOf(HasSubstr("spec.yaml:"), HasSubstr("malformed")));
}

}  // namespace
}  // namespace walkex::terrain
