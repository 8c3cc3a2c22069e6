// `walkex plot DIR`: a run's, a sweep's or a plan's plots by matplotlib, through the scripts the
// project ships (assets/plot/plot_run.py, plot_sweep.py, plot_plan.py), run with Debian's python3
// (where python3-matplotlib is; WALKEX_PYTHON names another interpreter).
#pragma once

#include <string>

namespace walkex::harness {

struct PlotCommand {
  std::string run_dir;
  std::string out_dir;  ///< "" → RUN_DIR/plots
  /// Under assets/: plot_run.py for a run (log.csv), plot_sweep.py for a sweep (sweep.json),
  /// plot_plan.py for a plan (plan.csv); "" → the one the folder's files call for.
  std::string script;
  /// The script's list of files into this file ("/dev/null": not shown; "" → inherited); its
  /// errors go to stderr all the same.
  std::string stdout_path;
};

/// The script's exit code: 0 written (it prints each file), 2 bad input, 3 matplotlib missing;
/// std::runtime_error when the interpreter cannot be started.
int runPlotCommand(const PlotCommand& cmd);

}  // namespace walkex::harness
