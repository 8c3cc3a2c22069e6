// A sweep's results: each sample's record (runs/<i>/sample.json), and what is made of them —
// sweep.json (every record, the pass rate with its Wilson interval overall and per value of each
// discrete parameter, the worst samples per limited metric, timing, provenance), rows.csv (one
// row per sample) and junit.xml (one testcase per sample). A merged set of shards gives the same
// files as one unsharded sweep, timing aside: everything here is a function of the records.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace walkex::harness::sweep {

struct SweepSpec;

/// The pass rate's 95 % Wilson score interval (Wilson 1927): sensible at 0 and n passes.
struct Proportion {
  std::int64_t passed = 0, n = 0;
  double rate() const { return n > 0 ? static_cast<double>(passed) / static_cast<double>(n) : 0.0; }
  std::pair<double, double> wilson95() const;
  nlohmann::json json() const;
};

/// A metric that measures this host's speed (tick times, real-time factor): it differs between
/// two runs of the same sample, and is never called a regression.
bool isTimingMetric(const std::string& metric);

/// What one sample's run came to. `status`: passed, failed (exit 3: a limit broken), error
/// (the run refused its input), timeout, crash (a signal).
nlohmann::json sampleRecord(const nlohmann::json& drawn, const std::string& status,
                            const nlohmann::json& run, double wall_s, const std::string& message);

struct Timing {
  double wall_s = 0.0;  ///< the sweep's (this invocation's)
  int workers = 1;
};

/// sweep.json's content from the records (sorted by index) of a spec's samples.
nlohmann::json summarize(const nlohmann::json& sweep, std::vector<nlohmann::json> records,
                         const nlohmann::json& provenance, const Timing& timing);
std::string rowsCsv(const nlohmann::json& summary);
std::string junitXml(const nlohmann::json& summary);
/// The stdout report: pass rates with intervals, worst samples with their replay commands.
std::string report(const nlohmann::json& summary);

/// sweep.json, rows.csv, junit.xml into `dir`, each atomically.
void writeResults(const std::string& dir, const nlohmann::json& summary);

}  // namespace walkex::harness::sweep
