// The columns of log.csv, one schema for `walkex run` and `walkex field`: the same names and units
// wherever both log a quantity, `time_s` first, units in the names, and one number format that
// reads back to the same double (the shortest round-trip form).
//
// Groups: every log has the core columns (pose, reference, timing, joints, stance). `walkex run`
// adds the twin's wheel contacts and, with the two-state filter, the estimate's error against the
// truth; `walkex field` adds its real-time figures. A row is filled in the header's order by
// LogRow::push and checked against the header's length.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "walkex/model/model.hpp"

namespace walkex::harness {

enum class LogGroup : unsigned {
  kCore = 0,
  kContacts = 1u << 0,  ///< the twin's wheel–soil contact per wheel (run)
  kEstimate = 1u << 1,  ///< the estimate's error against the truth, NEES (run, tsif)
  kRealtime = 1u << 2,  ///< monotonic time, lateness, link state, hold (field)
};
constexpr unsigned operator|(LogGroup a, LogGroup b) {
  return static_cast<unsigned>(a) | static_cast<unsigned>(b);
}
constexpr unsigned operator|(unsigned a, LogGroup b) { return a | static_cast<unsigned>(b); }

/// The header of a log with these groups (a LogGroup or their `|`).
std::vector<std::string> logColumns(const model::Model& model, unsigned groups);
/// A joint's position column: q_<joint>_rad, or _m for a prismatic joint.
std::string jointPositionColumn(const model::Joint& j);

/// A row of values, fixed size so the real-time loop can hand it over without allocating.
struct LogRow {
  static constexpr int kMaxColumns = 192;
  std::array<double, kMaxColumns> v{};
  int n = 0;
  void clear() { n = 0; }
  void push(double x) {
    if (n < kMaxColumns) v[static_cast<size_t>(n)] = x;
    ++n;
  }
};

/// Appends the row as one CSV line (shortest round-trip form of each value, '\n' at the end).
/// Throws std::logic_error when the row's length is not `columns`.
void appendCsvRow(const LogRow& row, size_t columns, std::string& out);
/// The header line, '\n' at the end.
std::string csvHeader(const std::vector<std::string>& columns);

}  // namespace walkex::harness
