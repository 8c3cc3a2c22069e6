// A run's log.csv read back as columns of numbers (render, report): a row with another count of
// cells, or a cell that is no number, is refused naming its line.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace walkex::harness {

struct LogTable {
  std::map<std::string, size_t> column;
  std::vector<std::vector<double>> rows;

  bool has(const std::string& name) const { return column.count(name) > 0; }
  /// std::runtime_error naming a column the log has not.
  double at(size_t row, const std::string& name) const;
};

/// std::invalid_argument "<path>:<line>: …" for a missing, empty or cut-short log.
LogTable readLogCsv(const std::string& path);

}  // namespace walkex::harness
