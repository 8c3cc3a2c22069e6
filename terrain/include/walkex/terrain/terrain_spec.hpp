// A terrain described in YAML (assets/terrain/*.yaml): extent and resolution, a base shape,
// seeded fractal noise, soil and mud patches, and terrain features that the planner's map may or
// may not contain. Field reference: docs/terrain.md.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "walkex/terrain/soil.hpp"

namespace walkex::terrain {

struct BaseShape {
  enum class Kind { kFlat, kSlope, kHills };
  Kind kind = Kind::kFlat;
  double grade_x = 0.0, grade_y = 0.0;        ///< slope: dz/dx, dz/dy
  double amplitude = 0.0, wavelength = 10.0;  ///< hills: peak height (m), wavelength (m)
};

/// Fractal (fBm) gradient noise: octaves of doubling frequency and halving amplitude.
struct NoiseSpec {
  double amplitude = 0.0;   ///< m, of the first octave
  double wavelength = 2.0;  ///< m, of the first octave
  int octaves = 1;
};

struct Feature {
  enum class Kind { kGaussianBump, kFlatTopBump, kStepEdge, kRock };
  Kind kind = Kind::kGaussianBump;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double height = 0.1;     ///< m (negative: a dip)
  double size = 0.3;       ///< Gaussian σ; flat-top and rock radius; step ramp width (m)
  double edge = 0.1;       ///< flat-top: width of its cosine flank (m)
  double direction = 0.0;  ///< step: rad about z of the uphill normal
  bool mapped = false;     ///< true: the planner's map has it too
};

/// Features drawn with the seed: `count` of one kind, uniform in the given ranges.
struct FeatureRange {
  Feature::Kind kind = Feature::Kind::kGaussianBump;
  int count = 0;
  Eigen::Vector2d x{0, 0}, y{0, 0}, height{0.05, 0.1}, size{0.2, 0.4};
  bool mapped = false;
};

/// What the planner is given.
struct MapSpec {
  double resolution = 0.0;       ///< m; 0: the truth's resolution
  double elevation_noise = 0.0;  ///< std of height errors, m
  bool flat_ground = false;      ///< the map is the plane z = 0
};

struct TerrainSpec {
  std::string source;
  double x_min = -10, x_max = 10, y_min = -10, y_max = 10;  ///< m
  double resolution = 0.1;                                  ///< m
  BaseShape base;
  NoiseSpec noise;
  SoilParameters ground;
  std::vector<SoilPatch> mud;
  std::vector<Feature> features;
  std::vector<FeatureRange> random_features;
  MapSpec map;
};

/// Parses YAML text; `source` names it in errors. Unknown keys, wrong types, non-finite or
/// out-of-range values throw SpecError with the line and the field's path.
TerrainSpec parseTerrainSpec(const std::string& yaml_text, const std::string& source);
TerrainSpec loadTerrainSpec(const std::string& path);

}  // namespace walkex::terrain
