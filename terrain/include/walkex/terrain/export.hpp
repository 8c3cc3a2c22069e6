// Writing height fields for people and tools: 16-bit PGM and PNG (heights scaled to the full
// 0…65535 range, the scale stated in a comment / text chunk) and CSV (x, y, z per vertex).
// Every file is written under a temporary name and renamed, so no partial file is left.
#pragma once

#include <string>

#include "walkex/terrain/height_field.hpp"

namespace walkex::terrain {

void writePgm16(const HeightField& field, const std::string& path);
void writePng16(const HeightField& field, const std::string& path);
void writeCsv(const HeightField& field, const std::string& path);

}  // namespace walkex::terrain
