#include "log_reader.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace walkex::harness {

double LogTable::at(size_t row, const std::string& name) const {
  const auto it = column.find(name);
  if (it == column.end()) throw std::runtime_error("log.csv: no column " + name);
  return rows.at(row)[it->second];
}

LogTable readLogCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot be opened (a run written with --no-log?)");
  LogTable log;
  std::string line;
  std::getline(in, line);
  size_t n = 0;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) log.column[line] = n++;
  if (!log.column.count("time_s"))
    throw std::invalid_argument(path + ":1: expected a log.csv header");
  for (int number = 2; std::getline(in, line); ++number) {
    // A last row without its newline is where a run stopped writing: cut anywhere, even after a
    // minus sign.
    const std::string cut = in.eof() ? " (a log cut short?)" : "";
    std::vector<double> row;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) {
      char* end = nullptr;
      row.push_back(std::strtod(line.c_str(), &end));
      if (end == line.c_str())
        throw std::invalid_argument(path + ":" + std::to_string(number) + ": '" + line +
                                    "' is not a number" + cut);
    }
    if (row.size() != n)
      throw std::invalid_argument(path + ":" + std::to_string(number) + ": expected " +
                                  std::to_string(n) + " values, got " + std::to_string(row.size()) +
                                  " (a log cut short?)");
    log.rows.push_back(std::move(row));
  }
  if (log.rows.empty()) throw std::invalid_argument(path + ": no rows");
  return log;
}

}  // namespace walkex::harness
