// `walkex report DIR`: one self-contained HTML page (images embedded, no network) for a run, a
// plan, a sweep or a sweep comparison (sweep-compare.json) folder. A run's: the verdict, each pass
// limit against its value, every metric, its plots (walkex plot) and three frames (walkex render:
// the start, the worst moment, the end). A sweep's: the pass rate with its interval, per family and
// per value, the worst samples and every sample that did not pass, with their replay commands. A
// plan's: its status, figures and plots. A comparison's: pass rates and the limited or moved
// metrics, before and after.
#pragma once

#include <string>

namespace walkex::harness {

struct ReportCommand {
  std::string dir;
  std::string out;  ///< "" → DIR/report.html
  bool progress = true;
};

/// Writes the page (through a temporary name) and returns its path; std::invalid_argument with
/// one line for a folder that is none of run, plan or sweep.
std::string runReportCommand(const ReportCommand& cmd);

}  // namespace walkex::harness
