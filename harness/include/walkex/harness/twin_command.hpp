// `walkex twin --terrain SPEC [--seed N] [--duration T] [--out DIR]`: the machine dropped at the
// nominal posture on a terrain and held by joint-level PD commands (no whole-body control),
// through the hydraulic actuators and sensors. Writes log.csv (one row per 100 Hz tick) and
// run.json (metrics).
#pragma once

#include <cstdint>
#include <string>

namespace walkex::harness {

struct TwinCommand {
  std::string terrain_path;
  std::uint64_t seed = 1;
  double duration_s = 5.0;
  std::string out_dir = "twin_out";
  double control_rate = 100.0;
};

/// Returns a summary for the user; `crashed`, when given, is set when the base, cabin or shovel
/// touched the terrain (the CLI's exit code 3). Throws on bad inputs or unwritable output.
std::string runTwinCommand(const TwinCommand& cmd, bool* crashed = nullptr);

}  // namespace walkex::harness
