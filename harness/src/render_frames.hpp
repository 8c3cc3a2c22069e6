// The frames of a run already read (its run.json and log.csv), for `walkex render` and the report
// (which has both in hand: neither file is read again).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run/log_reader.hpp"
#include "walkex/render/camera.hpp"

namespace walkex::harness {

struct RenderedFrame {
  std::filesystem::path path;
  double ms = 0.0;  ///< drawing and writing it
};

/// One PNG per log row (frame_<view>_<t>.png in `out`, created); the terrain regenerated from the
/// run's scenario, overrides and seed. `progress`: a line per frame on stderr.
std::vector<RenderedFrame> renderRunFrames(const nlohmann::json& run, const std::string& run_json,
                                           const LogTable& log, const std::vector<size_t>& rows,
                                           render::View view, int width, int height,
                                           const std::filesystem::path& out, bool progress);

}  // namespace walkex::harness
