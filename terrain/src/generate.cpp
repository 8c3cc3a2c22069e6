#include "walkex/terrain/generate.hpp"

#include <cmath>
#include <numbers>

#include "features.hpp"
#include "noise.hpp"
#include "walkex/common/check.hpp"

namespace walkex::terrain {
namespace {

// Independent streams per purpose, so that adding map noise does not move the features.
constexpr std::uint64_t kNoiseStream = 0x6e6f697365ull;    // "noise"
constexpr std::uint64_t kFeatureStream = 0x6665617475ull;  // "featu"
constexpr std::uint64_t kMapStream = 0x6d61706e6full;      // "mapno"

double baseHeight(const BaseShape& b, double x, double y) {
  switch (b.shape) {
    case BaseShape::Kind::kFlat:
      return 0.0;
    case BaseShape::Kind::kSlope:
      return b.gradeX() * x + b.gradeY() * y;
    case BaseShape::Kind::kHills: {
      const double k = 2.0 * std::numbers::pi / b.wavelength;
      return b.amplitude * std::sin(k * x) * std::sin(k * y);
    }
  }
  return 0.0;
}

double noiseHeight(const NoiseSpec& n, std::uint64_t seed, double x, double y) {
  double h = 0.0, amplitude = n.amplitude, frequency = 1.0 / n.wavelength;
  for (int o = 0; o < n.octaves; ++o) {
    h += amplitude * detail::gradientNoise(x * frequency, y * frequency,
                                           detail::splitmix64(seed ^ kNoiseStream) + o);
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return h;
}

int vertices(double lo, double hi, double res) {
  return static_cast<int>(std::floor((hi - lo) / res + 0.5)) + 1;
}

HeightField sample(const TerrainSpec& spec, const std::vector<Feature>& features,
                   std::uint64_t seed, double res, bool mapped_only) {
  HeightField f(spec.x_min(), spec.y_min(), res, vertices(spec.x_min(), spec.x_max(), res),
                vertices(spec.y_min(), spec.y_max(), res));
  for (int j = 0; j < f.ny(); ++j)
    for (int i = 0; i < f.nx(); ++i)
      f.at(i, j) =
          analyticHeight(spec, features, seed, f.x0() + i * res, f.y0() + j * res, mapped_only);
  return f;
}

}  // namespace

double analyticHeight(const TerrainSpec& spec, const std::vector<Feature>& features,
                      std::uint64_t seed, double x, double y, bool mapped_only) {
  double h = baseHeight(spec.base, x, y);
  if (spec.noise.amplitude > 0.0) h += noiseHeight(spec.noise, seed, x, y);
  for (const Feature& f : features)
    if (!mapped_only || f.mapped) h += detail::featureHeight(f, x, y);
  return h;
}

Terrain generate(const TerrainSpec& spec, std::uint64_t seed) {
  // A spec read from a file has passed its reader's checks; one built in code must hold them too.
  WALKEX_THROW_UNLESS(
      spec.resolution > 0.0 && spec.x_max() > spec.x_min() && spec.y_max() > spec.y_min(),
      "a spec with resolution > 0 and min < max on both axes, got resolution " +
          std::to_string(spec.resolution));
  Terrain t;
  for (const FeatureSpec& f : spec.features) t.features.push_back(f.feature());
  detail::Stream draws(seed ^ kFeatureStream);
  for (const FeatureRange& r : spec.random_features) {
    for (int k = 0; k < r.count; ++k) {
      Feature f;
      f.kind = r.kind;
      f.position = {draws.uniform(r.x[0], r.x[1]), draws.uniform(r.y[0], r.y[1])};
      f.height = draws.uniform(r.height[0], r.height[1]);
      f.size = draws.uniform(r.size[0], r.size[1]);
      f.edge = 0.3 * f.size;
      f.direction = draws.uniform(0.0, 2.0 * std::numbers::pi);
      f.mapped = r.mapped;
      t.features.push_back(f);
    }
  }
  t.truth = sample(spec, t.features, seed, spec.resolution, false);
  const double map_res = spec.map.resolution > 0.0 ? spec.map.resolution : spec.resolution;
  if (spec.map.flat_ground) {
    t.map = HeightField(spec.x_min(), spec.y_min(), map_res,
                        vertices(spec.x_min(), spec.x_max(), map_res),
                        vertices(spec.y_min(), spec.y_max(), map_res));
  } else {
    t.map = sample(spec, t.features, seed, map_res, true);
    if (spec.map.elevation_noise > 0.0) {
      detail::Stream errors(seed ^ kMapStream);
      for (int j = 0; j < t.map.ny(); ++j)
        for (int i = 0; i < t.map.nx(); ++i)
          t.map.at(i, j) += spec.map.elevation_noise * errors.gaussian();
    }
  }
  t.soil.ground = spec.ground();
  t.soil.patches = spec.mudPatches();
  return t;
}

}  // namespace walkex::terrain
