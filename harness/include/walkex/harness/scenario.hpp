// A scenario file (assets/scenarios/*.yaml): terrain, seed, duration, the scripted reference and
// the pass thresholds of `walkex run`. Strict: unknown keys and bad values fail on one line
// naming the file, line and field.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "walkex/control/reference/scripted_reference.hpp"

namespace walkex::harness {

struct Scenario {
  std::string source;
  std::string name;          ///< the file's stem
  std::string terrain_path;  ///< resolved against the scenario's folder
  std::uint64_t seed = 1;
  double duration_s = 10.0;
  double control_rate_hz = 100.0;
  enum class Motion { kStand, kPostureSine, kDriveStraight } motion = Motion::kStand;
  control::PostureSine sine;
  control::StraightDrive drive;
  /// metric name → the largest value that passes
  std::map<std::string, double> pass_max;
};

Scenario loadScenario(const std::string& path);

}  // namespace walkex::harness
