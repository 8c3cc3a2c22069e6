// Terrain generation: determinism, truth vs map, feature shapes, soil lookup.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "walkex/terrain/generate.hpp"

namespace walkex::terrain {
namespace {

TerrainSpec bumpsSpec() {
  return parseTerrainSpec(R"(
extent: {x: [-5, 5], y: [-4, 4]}
resolution: 0.1
features:
  - {kind: gaussian_bump, position: [-2, 0], height: 0.2, size: 0.3}
  - {kind: gaussian_bump, position: [2, 0], height: 0.15, size: 0.3, mapped: true}
  - {kind: flat_top_bump, position: [0, 2], height: 0.1, size: 0.5, edge: 0.2}
  - {kind: rock, position: [0, -2], height: 0.2, size: 0.4}
  - {kind: step_edge, position: [4, 0], height: 0.1, size: 0.2, direction_deg: 0}
)",
                          "bumps.yaml");
}

TEST(Generate, SameSpecAndSeedGiveBitIdenticalTerrain) {
  const TerrainSpec spec = parseTerrainSpec(R"(
extent: {x: [-5, 5], y: [-5, 5]}
resolution: 0.1
noise: {amplitude: 0.05, wavelength: 2, octaves: 4}
random_features: [{kind: rock, count: 8, x: [-4, 4], y: [-4, 4], height: [0.05, 0.2], size: [0.2, 0.4]}]
map: {resolution: 0.2, elevation_noise: 0.01}
)",
                                            "rand.yaml");
  const Terrain a = generate(spec, 42), b = generate(spec, 42), c = generate(spec, 43);
  EXPECT_EQ(a.truth.heights(), b.truth.heights());  // exact equality of every double
  EXPECT_EQ(a.map.heights(), b.map.heights());
  ASSERT_EQ(a.features.size(), 8u);
  EXPECT_EQ(a.features[3].position, b.features[3].position);
  EXPECT_NE(a.truth.heights(), c.truth.heights());
  EXPECT_NE(a.features[0].position, c.features[0].position);
}

TEST(Generate, UnmappedFeaturesAreInTheTruthOnly) {
  const TerrainSpec spec = bumpsSpec();
  const Terrain t = generate(spec, 1);
  EXPECT_NEAR(t.truth.height(-2, 0), 0.2, 1e-12);  // unmapped
  EXPECT_NEAR(t.map.height(-2, 0), 0.0, 1e-12);
  EXPECT_NEAR(t.truth.height(2, 0), 0.15, 1e-12);  // mapped
  EXPECT_NEAR(t.map.height(2, 0), 0.15, 1e-12);
  EXPECT_GT(t.truth.height(0, 2), 0.09);
  EXPECT_NEAR(t.map.height(0, 2), 0.0, 1e-12);
}

TEST(Generate, TruthSamplesTheAnalyticSurfaceAndFeatureShapes) {
  const TerrainSpec spec = bumpsSpec();
  const Terrain t = generate(spec, 1);
  for (int j = 0; j < t.truth.ny(); j += 7)
    for (int i = 0; i < t.truth.nx(); i += 5) {
      const double x = t.truth.x0() + i * 0.1, y = t.truth.y0() + j * 0.1;
      EXPECT_EQ(t.truth.at(i, j), analyticHeight(spec, t.features, 1, x, y, false));
    }
  const auto h = [&](double x, double y) {
    return analyticHeight(spec, t.features, 1, x, y, false);
  };
  EXPECT_NEAR(h(-2 + 0.3, 0), 0.2 * std::exp(-0.5), 1e-12);  // Gaussian at 1σ
  EXPECT_NEAR(h(0.4, 2), 0.1, 1e-12);                        // flat top
  EXPECT_NEAR(h(0.6, 2), 0.05, 1e-12);                       // half way down its flank
  EXPECT_NEAR(h(0, -2), 0.2, 1e-12);                         // rock peak
  EXPECT_NEAR(h(0.4, -2), 0.0, 1e-12);                       // rock rim
  EXPECT_NEAR(h(3.85, 0), 0.0, 1e-12);                       // below the step
  EXPECT_NEAR(h(4.15, 0), 0.1, 1e-12);                       // above it
  EXPECT_NEAR(h(4.0, 0), 0.05, 1e-12);
}

TEST(Generate, MapIsCoarserWithTheRequestedHeightErrors) {
  const TerrainSpec spec = parseTerrainSpec(R"(
extent: {x: [-10, 10], y: [-10, 10]}
resolution: 0.1
base: {shape: slope, grade_x: 0.05}
map: {resolution: 0.25, elevation_noise: 0.02}
)",
                                            "noisy.yaml");
  const Terrain t = generate(spec, 5);
  EXPECT_DOUBLE_EQ(t.map.resolution(), 0.25);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int j = 0; j < t.map.ny(); ++j)
    for (int i = 0; i < t.map.nx(); ++i) {
      const double e = t.map.at(i, j) - 0.05 * (t.map.x0() + i * 0.25);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, 0.02, 0.002);
  EXPECT_NEAR(mean, 0.0, 0.002);
}

TEST(Generate, FlatGroundMapAndSoilLookup) {
  const TerrainSpec spec = parseTerrainSpec(R"(
extent: {x: [-5, 5], y: [-5, 5]}
base: {shape: hills, amplitude: 0.5, wavelength: 8}
mud:
  - {shape: ellipse, center: [1, 0], semi_axes: [2, 1], rotation_deg: 90, soil: {n: 0.5, k_c: 13190, k_phi: 692150}}
  - {shape: polygon, vertices: [[-4, -4], [-2, -4], [-2, -2]], soil: {n: 0.7}}
map: {flat_ground: true}
)",
                                            "soil.yaml");
  const Terrain t = generate(spec, 3);
  EXPECT_EQ(t.map.maxHeight(), 0.0);
  EXPECT_EQ(t.map.minHeight(), 0.0);
  EXPECT_GT(t.truth.maxHeight(), 0.4);
  EXPECT_EQ(t.soil.at(1, 1.8).n, 0.5);  // inside the ellipse turned upright
  EXPECT_EQ(t.soil.at(2.5, 0).n, 1.1);  // outside it: firm ground
  EXPECT_EQ(t.soil.at(-2.2, -3.5).n, 0.7);
  EXPECT_EQ(t.soil.at(-3.5, -2.2).n, 1.1);  // the other side of the triangle's diagonal
}

}  // namespace
}  // namespace walkex::terrain

namespace walkex::terrain {
namespace {

TEST(Features, BoxTrenchFiniteStepAndHeadedSlope) {
  const TerrainSpec spec = parseTerrainSpec(R"(
extent: {x: [-10, 10], y: [-10, 10]}
resolution: 0.05
base: {shape: slope, grade: 0.1, heading_deg: 90}
features:
  - {kind: box, position: [0, 0], length: 2, width: 1, height: 0.2, direction_deg: 90, ramp: 0.5}
  - {kind: trench, position: [5, 5], length: 4, width: 0.6, height: 0.4}
  - {kind: step_edge, position: [-5, -5], height: 0.3, size: 0.2, direction_deg: 0, length: 2}
)",
                                            "features.yaml");
  const Terrain t = generate(spec, 1);
  // The slope rises along +y (heading 90°): 0.1 per metre.
  const auto ground = [](double /*x*/, double y) { return 0.1 * y; };
  const auto above = [&](double x, double y) { return t.truth.height(x, y) - ground(x, y); };
  // Box: 2 m along y (turned 90°), 1 m along x; flat top, sides running out over 0.5 m.
  EXPECT_NEAR(above(0.0, 0.9), 0.2, 1e-9);
  EXPECT_NEAR(above(0.45, 0.0), 0.2, 1e-9);
  EXPECT_NEAR(above(0.75, 0.0), 0.1, 1e-9);  // halfway down its ramp
  EXPECT_NEAR(above(0.0, 1.5), 0.0, 1e-9);   // beyond it
  // Trench: dug 0.4 m, vertical sides.
  EXPECT_NEAR(above(5.0, 5.0), -0.4, 1e-9);
  EXPECT_NEAR(above(6.9, 5.0), -0.4, 1e-9);
  EXPECT_NEAR(above(5.0, 5.5), 0.0, 1e-9);
  // A step 2 m long: up beyond its edge, within its length only.
  EXPECT_NEAR(above(-4.0, -5.0), 0.3, 1e-9);
  EXPECT_NEAR(above(-4.0, -5.9), 0.3, 1e-9);
  EXPECT_NEAR(above(-4.0, -3.5), 0.0, 1e-9);
  EXPECT_NEAR(above(-6.0, -5.0), 0.0, 1e-9);
}

TEST(Features, BadValuesAreRefused) {
  const auto refusal = [](const std::string& text) {
    try {
      parseTerrainSpec(text, "f.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal("features:\n  - {kind: box, position: [0, 0], width: 1}\n")
                .rfind("f.yaml:2: features[0].length: expected a positive length and width", 0),
            0u);
  EXPECT_EQ(refusal("features:\n  - {kind: trench, position: [0, 0], length: 1, width: 1, "
                    "height: -0.2}\n")
                .rfind("f.yaml:2: features[0].height: expected a trench's depth, positive", 0),
            0u);
  EXPECT_EQ(refusal("base: {shape: slope, grade: 0.2}\n")
                .rfind("f.yaml:1: base.grade: expected grade and heading_deg together", 0),
            0u);
  EXPECT_EQ(refusal("soil: {wheel_friction: 0.6, cohesion: 100}\n")
                .rfind("f.yaml:1: soil.wheel_friction: expected wheel_friction or", 0),
            0u);
}

TEST(Features, PlainWheelFrictionIsTheShearLimitOverTheLoad) {
  const TerrainSpec spec = parseTerrainSpec("soil: {wheel_friction: 0.55}\n", "mu.yaml");
  const SoilParameters s = spec.ground();
  EXPECT_EQ(s.cohesion, 0.0);
  EXPECT_NEAR(std::tan(s.friction_angle), 0.55, 1e-15);  // A·c + W·tan φ = μ·W
}

}  // namespace
}  // namespace walkex::terrain
