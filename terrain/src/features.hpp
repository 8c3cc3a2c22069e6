// Height of one terrain feature at a point (zero far from it). Shapes: docs/terrain.md.
#pragma once

#include "walkex/terrain/terrain_spec.hpp"

namespace walkex::terrain::detail {

double featureHeight(const Feature& f, double x, double y);

}  // namespace walkex::terrain::detail
