// `walkex plot RUN_DIR`: the run's plots by matplotlib, through the script the project ships
// (assets/plot/plot_run.py), run with Debian's python3 (where python3-matplotlib is; WALKEX_PYTHON
// names another interpreter).
#pragma once

#include <string>

namespace walkex::harness {

struct PlotCommand {
  std::string run_dir;
  std::string out_dir;  ///< "" → RUN_DIR/plots
  bool quiet = false;   ///< the script's list of files not printed (its errors still are)
};

/// The script's exit code: 0 written (it prints each file), 2 bad input, 3 matplotlib missing;
/// std::runtime_error when the interpreter cannot be started.
int runPlotCommand(const PlotCommand& cmd);

}  // namespace walkex::harness
