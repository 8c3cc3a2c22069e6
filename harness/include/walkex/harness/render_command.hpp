// `walkex render RUN_DIR`: frames of a finished run (its log.csv and run.json) drawn by the twin's
// offscreen renderer: the truth terrain regenerated from the run's scenario, overrides and seed,
// the machine at the logged state, the reference and executed base paths, the wheels' normal
// forces as arrows.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace walkex::harness {

struct RenderCommand {
  std::string run_dir;
  std::vector<double> times;  ///< --t (repeatable); none and no --every: the run's last row
  double every_s = 0.0;       ///< a frame every this many seconds of the run (0: off)
  std::string view = "chase";
  std::string size = "800x600";
  std::string out_dir;  ///< "" → RUN_DIR/frames
  bool progress = true;
  /// With --every: the frames also as video_<view>.mp4 (ffmpeg, H.264), played in the run's time.
  bool video = false;
};

/// Writes frame_<view>_<t>.png per frame; returns what it wrote, a line per frame with the time
/// the frame took. std::invalid_argument / runtime_error with one line for a folder that is not a
/// run, a log.csv cut short, a time outside the run.
std::string runRenderCommand(const RenderCommand& cmd);

}  // namespace walkex::harness
