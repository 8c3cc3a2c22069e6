// Turning a spec and a seed into the terrain the twin drives on (truth) and the one the planner
// plans on (map). Same spec and seed → bit-identical truth and map.
#pragma once

#include <cstdint>
#include <vector>

#include "walkex/terrain/height_field.hpp"
#include "walkex/terrain/soil.hpp"
#include "walkex/terrain/terrain_spec.hpp"

namespace walkex::terrain {

struct Terrain {
  HeightField truth;  ///< everything: base, noise, every feature
  HeightField map;    ///< base, noise and mapped features only; coarser; map errors
  SoilMap soil;
  std::vector<Feature> features;  ///< all features, the seeded ones resolved
};

Terrain generate(const TerrainSpec& spec, std::uint64_t seed);

/// The truth surface's analytic height (what the grid samples), for tests and resampling.
double analyticHeight(const TerrainSpec& spec, const std::vector<Feature>& features,
                      std::uint64_t seed, double x, double y, bool mapped_only);

}  // namespace walkex::terrain
