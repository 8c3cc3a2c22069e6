#include "walkex/harness/sweep/results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <boost/math/distributions/normal.hpp>

#include "../output.hpp"

namespace walkex::harness::sweep {
namespace {

/// How many of the worst samples a metric lists.
constexpr int kWorstPerMetric = 3;

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string valueText(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string percentText(const Proportion& p) {
  const auto [lo, hi] = p.wilson95();
  return std::to_string(p.passed) + "/" + std::to_string(p.n) + " = " +
         fmt("%.1f", 100.0 * p.rate()) + " % [" + fmt("%.1f", 100.0 * lo) + ", " +
         fmt("%.1f", 100.0 * hi) + "]";
}

/// Per limited metric, the samples that came closest to (or went furthest over) its limit.
nlohmann::json worstSamples(
    std::map<std::string, std::vector<std::pair<double, const nlohmann::json*>>>& limited) {
  nlohmann::json worst = nlohmann::json::object();
  for (auto& [metric, list] : limited) {
    std::stable_sort(list.begin(), list.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (int k = 0; k < std::min<int>(kWorstPerMetric, static_cast<int>(list.size())); ++k) {
      const nlohmann::json& r = *list[k].second;
      worst[metric].push_back({{"index", r["index"]},
                               {"value", r["metrics"][metric]},
                               {"limit", r["limits"][metric]},
                               {"label", r["label"]},
                               {"replay", r["replay"]}});
    }
  }
  return worst;
}

}  // namespace

bool isTimingMetric(const std::string& metric) {
  return metric.find("tick_") != std::string::npos || metric == "realtime_factor" ||
         metric.find("time_s") != std::string::npos || metric.find("wall_s") != std::string::npos;
}

std::pair<double, double> Proportion::wilson95() const {
  if (n == 0) return {0.0, 1.0};
  const double z = boost::math::quantile(boost::math::normal_distribution<double>(), 0.975);
  const double nn = static_cast<double>(n), p = rate(), z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

nlohmann::json Proportion::json() const {
  const auto [lo, hi] = wilson95();
  return {{"passed", passed}, {"n", n}, {"rate", rate()}, {"wilson95", {lo, hi}}};
}

nlohmann::json sampleRecord(const nlohmann::json& drawn, const std::string& status,
                            const nlohmann::json& run, double wall_s, const std::string& message) {
  nlohmann::json r = drawn;
  r["status"] = status;
  r["passed"] = status == "passed";
  r["failures"] =
      run.is_object() && run.contains("failures") ? run["failures"] : nlohmann::json::array();
  if (!message.empty()) r["failures"].push_back(message);
  r["metrics"] =
      run.is_object() && run.contains("metrics") ? run["metrics"] : nlohmann::json::object();
  r["wall_s"] = wall_s;
  r["simulated_s"] = run.is_object() ? run.value("duration_s", 0.0) : 0.0;
  // What of the run's wall time was its own work — its reference (planned, or scripted) and its
  // loop — not start-up, settling and writing.
  double work = 0.0;
  if (run.is_object() && run.contains("metrics") && run["metrics"].contains("realtime_factor")) {
    const double rt = run["metrics"]["realtime_factor"].get<double>();
    if (rt > 0.0) work += r["simulated_s"].get<double>() / rt;
    if (run.contains("plan") && run["plan"].contains("solve_time_s"))
      work += run["plan"]["solve_time_s"].get<double>();
    work += run["metrics"].value("reference_wall_s", 0.0);  // a scripted reference's building
  }
  r["work_s"] = work;
  r["settle_s"] =
      run.is_object() && run.contains("metrics") ? run["metrics"].value("settle_wall_s", 0.0) : 0.0;
  return r;
}

nlohmann::json summarize(const nlohmann::json& sweep, std::vector<nlohmann::json> records,
                         const nlohmann::json& provenance, const Timing& timing) {
  std::sort(records.begin(), records.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a["index"].get<std::int64_t>() < b["index"].get<std::int64_t>();
  });
  nlohmann::json s;
  s["sweep"] = sweep;
  s["provenance"] = provenance;
  Proportion all;
  std::map<std::string, Proportion> by_family;
  std::map<std::string, std::map<std::string, Proportion>> by_value;
  std::set<std::string> discrete;
  for (const auto& p : sweep["parameters"])
    if (p["kind"] == "uniform_discrete" || p["kind"] == "grid")
      discrete.insert(p["key"].get<std::string>());
  std::map<std::string, std::int64_t> statuses;
  double simulated = 0.0, wall = 0.0, work = 0.0, settle = 0.0;
  // metric → (ratio to its limit, record) of the samples that reached it.
  std::map<std::string, std::vector<std::pair<double, const nlohmann::json*>>> limited;
  for (const nlohmann::json& r : records) {
    const bool ok = r["passed"].get<bool>();
    ++all.n;
    all.passed += ok;
    Proportion& f = by_family[r["family"].get<std::string>()];
    ++f.n;
    f.passed += ok;
    for (const auto& [key, v] : r["parameters"].items()) {
      if (!discrete.count(key)) continue;
      Proportion& pv = by_value[key][valueText(v)];
      ++pv.n;
      pv.passed += ok;
    }
    ++statuses[r["status"].get<std::string>()];
    simulated += r["simulated_s"].get<double>();
    wall += r["wall_s"].get<double>();
    work += r["work_s"].get<double>();
    settle += r.value("settle_s", 0.0);
    for (const auto& [metric, limit] : r["limits"].items()) {
      if (!r["metrics"].contains(metric) || !r["metrics"][metric].is_number()) continue;
      // How close to failing: v/|max| for an upper bound, −v/|min| for a lower bound alone.
      const double v = r["metrics"][metric].get<double>();
      const bool upper = limit.is_number() || limit.contains("max");
      const double l =
          limit.is_number() ? limit.get<double>() : limit.value(upper ? "max" : "min", 0.0);
      const double scale = l != 0.0 ? std::abs(l) : 1.0;
      limited[metric].emplace_back(upper ? v / scale : -v / scale, &r);
    }
  }
  s["finished"] = records.size();
  s["status_counts"] = statuses;
  s["pass"] = all.json();
  for (const auto& [family, p] : by_family) s["by_family"][family] = p.json();
  s["by_value"] = nlohmann::json::object();
  for (const auto& [key, values] : by_value)
    for (const auto& [value, p] : values) s["by_value"][key][value] = p.json();
  s["worst"] = worstSamples(limited);
  s["not_run_through"] = nlohmann::json::array();  // timeouts, crashes, errors: replay these
  for (const nlohmann::json& r : records)
    if (r["status"] != "passed" && r["status"] != "failed")
      s["not_run_through"].push_back({{"index", r["index"]},
                                      {"status", r["status"]},
                                      {"label", r["label"]},
                                      {"replay", r["replay"]}});
  s["timing"] = {
      {"wall_s", timing.wall_s},
      {"workers", timing.workers},
      {"simulated_s", simulated},
      {"simulated_per_wall_s", timing.wall_s > 0.0 ? simulated / timing.wall_s : 0.0},
      {"runs_wall_s", wall},
      // How busy the workers were: the runs' wall time over workers × the sweep's.
      {"worker_utilization", timing.wall_s > 0.0 ? wall / (timing.workers * timing.wall_s) : 0.0},
      // Process start, settling on the terrain, writing: a run's wall time less its work.
      {"overhead_fraction", wall > 0.0 ? std::max(0.0, 1.0 - work / wall) : 0.0},
      // Of it, settling the machine on its terrain before the run (the standing start).
      {"settling_fraction", wall > 0.0 ? settle / wall : 0.0}};
  s["samples"] = std::move(records);
  return s;
}

std::string rowsCsv(const nlohmann::json& summary) {
  std::vector<std::string> params, metrics;
  for (const auto& p : summary["sweep"]["parameters"]) params.push_back(p["key"]);
  std::set<std::string> metric_set;
  for (const auto& r : summary["samples"])
    for (const auto& [k, v] : r["metrics"].items())
      if (v.is_number() || v.is_boolean()) metric_set.insert(k);
  metrics.assign(metric_set.begin(), metric_set.end());
  std::ostringstream os;
  os << "index,family,status,passed,seed";
  for (const auto& p : params) os << "," << csvField(p);
  for (const auto& m : metrics) os << "," << m;
  os << ",wall_s\n";
  for (const auto& r : summary["samples"]) {
    os << r["index"].get<std::int64_t>() << "," << csvField(r["family"]) << ","
       << r["status"].get<std::string>() << "," << (r["passed"].get<bool>() ? 1 : 0) << ","
       << r["seed"].get<std::uint64_t>();
    for (const auto& p : params)
      os << "," << (r["parameters"].contains(p) ? csvField(valueText(r["parameters"][p])) : "");
    for (const auto& m : metrics) {
      os << ",";
      if (!r["metrics"].contains(m)) continue;
      const auto& v = r["metrics"][m];
      if (v.is_boolean())
        os << (v.get<bool>() ? 1 : 0);
      else
        os << v.dump();
    }
    os << "," << fmt("%.3f", r["wall_s"].get<double>()) << "\n";
  }
  return os.str();
}

std::string junitXml(const nlohmann::json& summary) {
  const std::string suite = "walkex.sweep." + summary["sweep"]["name"].get<std::string>();
  std::int64_t failures = 0, errors = 0;
  double time = 0.0;
  for (const auto& r : summary["samples"]) {
    failures += r["status"] == "failed";
    errors += r["status"] != "failed" && r["status"] != "passed";
    time += r["wall_s"].get<double>();
  }
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  os << "<testsuites name=\"" << markupEscape(suite) << "\" tests=\"" << summary["samples"].size()
     << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" time=\""
     << fmt("%.3f", time) << "\">\n";
  os << "  <testsuite name=\"" << markupEscape(suite) << "\" tests=\"" << summary["samples"].size()
     << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\"0\" time=\""
     << fmt("%.3f", time) << "\">\n";
  for (const auto& r : summary["samples"]) {
    const std::string name = "sample " + std::to_string(r["index"].get<std::int64_t>()) +
                             (r["label"].get<std::string>().empty() ? "" : ": ") +
                             r["label"].get<std::string>();
    os << "    <testcase classname=\"" << markupEscape(suite + "." + r["family"].get<std::string>())
       << "\" name=\"" << markupEscape(name) << "\" time=\""
       << fmt("%.3f", r["wall_s"].get<double>()) << "\"";
    const std::string status = r["status"];
    if (status == "passed") {
      os << "/>\n";
      continue;
    }
    std::string message;
    for (const auto& f : r["failures"])
      message += (message.empty() ? "" : "; ") + f.get<std::string>();
    const char* tag = status == "failed" ? "failure" : "error";
    os << ">\n      <" << tag << " message=\"" << markupEscape(message) << "\" type=\"" << status
       << "\">" << markupEscape("replay: " + r["replay"].get<std::string>()) << "</" << tag
       << ">\n    </testcase>\n";
  }
  os << "  </testsuite>\n</testsuites>\n";
  return os.str();
}

std::string report(const nlohmann::json& s) {
  std::ostringstream os;
  const auto pass = [](const nlohmann::json& j) {
    Proportion p;
    p.passed = j["passed"].get<std::int64_t>();
    p.n = j["n"].get<std::int64_t>();
    return percentText(p);
  };
  const auto& t = s["timing"];
  os << s["sweep"]["name"].get<std::string>() << ": " << s["finished"].get<std::int64_t>() << " of "
     << s["sweep"]["shard_samples"].get<std::int64_t>() << " samples finished, passed "
     << pass(s["pass"]) << " (Wilson 95 %)\n";
  if (s["by_family"].size() > 1)
    for (const auto& [family, p] : s["by_family"].items())
      os << "  " << family << ": " << pass(p) << "\n";
  for (const auto& [key, values] : s["by_value"].items()) {
    if (key == "scenario") continue;
    os << "  by " << key << ":\n";
    for (const auto& [value, p] : values.items()) os << "    " << value << ": " << pass(p) << "\n";
  }
  for (const auto& [metric, list] : s["worst"].items()) {
    os << "  worst " << metric << " (limit " << list[0]["limit"].dump() << "):\n";
    for (const auto& w : list)
      os << "    " << fmt("%.4g", w["value"].get<double>()) << "  sample "
         << w["index"].get<std::int64_t>() << " (" << w["label"].get<std::string>() << ")  → "
         << w["replay"].get<std::string>() << "\n";
  }
  for (const auto& n : s["not_run_through"])
    os << "  " << n["status"].get<std::string>() << ": sample " << n["index"].get<std::int64_t>()
       << " (" << n["label"].get<std::string>() << ")  → " << n["replay"].get<std::string>()
       << "\n";
  os << "  " << fmt("%.1f", t["simulated_s"].get<double>()) << " simulated s in "
     << fmt("%.1f", t["wall_s"].get<double>()) << " s on " << t["workers"].get<int>()
     << " workers: " << fmt("%.2f", t["simulated_per_wall_s"].get<double>())
     << " simulated s per wall s; per-run overhead "
     << fmt("%.1f", 100.0 * t["overhead_fraction"].get<double>()) << " % of a run's wall time ("
     << fmt("%.1f", 100.0 * t.value("settling_fraction", 0.0)) << " % settling); workers busy "
     << fmt("%.0f", 100.0 * t.value("worker_utilization", 0.0)) << " % of the time\n";
  return os.str();
}

void writeResults(const std::string& dir, const nlohmann::json& summary) {
  const auto at = [&](const char* f) { return (std::filesystem::path(dir) / f).string(); };
  writeAtomically(at("rows.csv"), rowsCsv(summary));
  writeAtomically(at("junit.xml"), junitXml(summary));
  writeAtomically(at("sweep.json"), summary.dump(2) + "\n");
}

}  // namespace walkex::harness::sweep
