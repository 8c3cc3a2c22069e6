// `walkex terrain <spec.yaml> --seed N --out DIR`: generate a terrain and write its truth and map
// as 16-bit PGM and PNG and as CSV, plus terrain.json describing them.
#pragma once

#include <cstdint>
#include <string>

namespace walkex::harness {

struct TerrainCommand {
  std::string spec_path;
  std::uint64_t seed = 0;
  std::string out_dir = "terrain_out";
};

/// Returns a one-paragraph summary for the user. Throws on bad specs or unwritable output.
std::string runTerrainCommand(const TerrainCommand& cmd);

}  // namespace walkex::harness
