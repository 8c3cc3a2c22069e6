// `walkex rehearsal-report --field DIR --sim DIR --scenario FILE`: judges a two-process rehearsal
// (`walkex ecu-sim` + `walkex field`) the way `walkex run` judges an in-process run. The twin's
// truth (ecu-sim's truth.csv, on CLOCK_MONOTONIC) is interpolated at each field tick's time and
// fed with the reference the field runner ran (its reference.csv) to the same RunMetrics; the
// scenario's pass thresholds apply unchanged. The field runner's timing figures come alongside.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace walkex::harness {

struct RehearsalReportCommand {
  std::string field_dir, sim_dir, scenario_path;
  std::string out;  ///< empty: FIELD_DIR/rehearsal.json
};

/// Writes and returns rehearsal.json (passed, failures, metrics, timing). Throws naming the file
/// and line on anything it cannot read.
nlohmann::json rehearsalReport(const RehearsalReportCommand& cmd);

}  // namespace walkex::harness
