#include "walkex/harness/sweep/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <ostream>
#include <set>
#include <stdexcept>

#include <boost/math/distributions/hypergeometric.hpp>
#include <boost/math/distributions/normal.hpp>
#include <nlohmann/json.hpp>

#include "../output.hpp"
#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/harness/sweep/results.hpp"

namespace walkex::harness::sweep {
namespace fs = std::filesystem;
namespace {

nlohmann::json readSweep(const std::string& path) {
  const fs::path p = fs::is_directory(path) ? fs::path(path) / "sweep.json" : fs::path(path);
  if (!fs::exists(p))
    throw std::invalid_argument("sweep compare: " + p.string() +
                                ": not found (a sweep's --out folder or its sweep.json)");
  return nlohmann::json::parse(config::readFileText(p.string()));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

double fisherExactTwoSided(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
  const std::int64_t n1 = a + b, k = a + c, n = a + b + c + d;
  if (n1 == 0 || n1 == n || k == 0 || k == n) return 1.0;  // a margin is empty: no evidence
  // X, the passes among the base's runs, is hypergeometric given the margins.
  const boost::math::hypergeometric_distribution<double> h(
      static_cast<unsigned>(k), static_cast<unsigned>(n1), static_cast<unsigned>(n));
  const double observed = boost::math::pdf(h, static_cast<unsigned>(a));
  const auto lo = static_cast<std::int64_t>(std::max<std::int64_t>(0, n1 + k - n));
  const auto hi = std::min(n1, k);
  double p = 0.0;
  for (std::int64_t x = lo; x <= hi; ++x) {
    const double px = boost::math::pdf(h, static_cast<unsigned>(x));
    if (px <= observed * (1.0 + 1e-7)) p += px;  // the relative slack: ties in floating point
  }
  return std::min(1.0, p);
}

MannWhitney mannWhitney(const std::vector<double>& first, const std::vector<double>& second) {
  MannWhitney r;
  const std::size_t n1 = first.size(), n2 = second.size(), n = n1 + n2;
  if (n1 == 0 || n2 == 0) return r;
  std::vector<std::pair<double, int>> all;
  for (const double v : first) all.emplace_back(v, 0);
  for (const double v : second) all.emplace_back(v, 1);
  std::sort(all.begin(), all.end());
  double rank_first = 0.0, ties = 0.0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && all[j].first == all[i].first) ++j;
    const double t = static_cast<double>(j - i), mid = 0.5 * static_cast<double>(i + 1 + j);
    ties += t * t * t - t;
    for (std::size_t k = i; k < j; ++k)
      if (all[k].second == 0) rank_first += mid;
    i = j;
  }
  const double a = static_cast<double>(n1), b = static_cast<double>(n2),
               nn = static_cast<double>(n);
  r.u = rank_first - a * (a + 1) / 2;
  const double mean = a * b / 2;
  const double var = a * b / 12 * ((nn + 1) - ties / (nn * (nn - 1)));
  if (!(var > 0)) return r;
  const double d = r.u - mean;  // > 0: the first tends larger
  const double corrected = std::max(0.0, std::abs(d) - 0.5);
  r.z = -(d > 0 ? corrected : -corrected) / std::sqrt(var);
  const boost::math::normal_distribution<double> normal;
  r.p = std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(normal, std::abs(r.z))));
  return r;
}

namespace {

using Records = std::vector<const nlohmann::json*>;

std::vector<double> metricValues(const Records& records, const std::string& m) {
  std::vector<double> x;
  for (const auto* r : records)
    if ((*r)["metrics"].contains(m) && (*r)["metrics"][m].is_number())
      x.push_back((*r)["metrics"][m].get<double>());
  return x;
}

/// Each metric of one family: the Mann–Whitney shift, a regression where a limited metric grew.
nlohmann::json compareMetrics(const Records& b, const Records& n, double alpha, bool& regressed,
                              std::ostream& os) {
  // The metrics both sides have, as numbers; a limited metric is lower-is-better under an upper
  // bound, higher-is-better under a lower bound alone.
  std::set<std::string> metrics, limited, higher_better;
  for (const auto* r : b)
    for (const auto& [k, v] : (*r)["metrics"].items())
      if (v.is_number()) metrics.insert(k);
  for (const auto* r : n)
    for (const auto& [k, v] : (*r)["limits"].items()) {
      limited.insert(k);
      if (v.is_object() && !v.contains("max")) higher_better.insert(k);
    }
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& m : metrics) {
    const std::vector<double> xb = metricValues(b, m), xn = metricValues(n, m);
    if (xb.empty() || xn.empty()) continue;
    const MannWhitney mw = mannWhitney(xb, xn);
    const double mb = median(xb), mn = median(xn);
    const bool judged = limited.count(m) && !isTimingMetric(m);
    const bool worse = judged && mw.p < alpha && (higher_better.count(m) ? mw.z < 0 : mw.z > 0);
    regressed = regressed || worse;
    out[m] = {{"median_base", mb}, {"median_new", mn}, {"u", mw.u},
              {"z", mw.z},         {"p", mw.p},        {"limited", limited.count(m) > 0},
              {"regressed", worse}};
    if (!judged && !(mw.p < alpha)) continue;  // the table shows the limited and the moved
    char line[256];
    std::snprintf(line, sizeof line, "  %-32s median %-12.4g  median %-12.4g  %-8.2g %s\n",
                  m.c_str(), mb, mn, mw.p,
                  worse ? "REGRESSED"
                  : mw.p < alpha
                      ? (judged ? "better" : (isTimingMetric(m) ? "moved (timing)" : "moved"))
                      : "same");
    os << line;
  }
  return out;
}

/// One family: the pass rates with Fisher's test, then its metrics.
nlohmann::json compareFamily(const std::string& family, const Records& b, const Records& n,
                             double alpha, bool& regressed, std::ostream& os) {
  Proportion pb, pn;
  for (const auto* r : b) pb.n++, pb.passed += (*r)["passed"].get<bool>();
  for (const auto* r : n) pn.n++, pn.passed += (*r)["passed"].get<bool>();
  const double p = fisherExactTwoSided(pb.passed, pb.n - pb.passed, pn.passed, pn.n - pn.passed);
  const bool worse = pb.n > 0 && pn.n > 0 && pn.rate() < pb.rate() && p < alpha;
  regressed = regressed || worse;
  char line[256];
  std::snprintf(line, sizeof line,
                "%-34s %4lld/%-4lld %6.1f %%   %4lld/%-4lld %6.1f %%   %-8.2g %s\n", family.c_str(),
                static_cast<long long>(pb.passed), static_cast<long long>(pb.n), 100 * pb.rate(),
                static_cast<long long>(pn.passed), static_cast<long long>(pn.n), 100 * pn.rate(), p,
                pb.n == 0 || pn.n == 0 ? "one side only"
                : worse                ? "REGRESSED"
                : p < alpha            ? "better"
                                       : "same");
  os << line;
  nlohmann::json f = {
      {"pass_base", pb.json()}, {"pass_new", pn.json()}, {"pass_p", p}, {"pass_regressed", worse}};
  f["metrics"] = compareMetrics(b, n, alpha, regressed, os);
  return f;
}

}  // namespace

int compareSweeps(const std::string& base_path, const std::string& next_path,
                  const std::string& json_out, double alpha, std::ostream& os) {
  if (!(alpha > 0.0 && alpha < 1.0))
    throw std::invalid_argument("--alpha: expected a significance level in (0, 1)");
  const nlohmann::json base = readSweep(base_path), next = readSweep(next_path);
  std::map<std::string, std::pair<Records, Records>> families;  // family → each side's records
  for (const auto& r : base["samples"])
    families[r["family"].get<std::string>()].first.push_back(&r);
  for (const auto& r : next["samples"])
    families[r["family"].get<std::string>()].second.push_back(&r);
  nlohmann::json out = {{"base", base_path}, {"new", next_path}, {"alpha", alpha}};
  out["families"] = nlohmann::json::object();
  bool regressed = false;
  os << "family / metric                     base                 new                  p        "
        "verdict\n";
  for (const auto& [family, sides] : families)
    out["families"][family] =
        compareFamily(family, sides.first, sides.second, alpha, regressed, os);
  out["regressed"] = regressed;
  if (const auto parent = std::filesystem::path(json_out).parent_path(); !parent.empty())
    std::filesystem::create_directories(parent);
  writeAtomically(json_out, out.dump(2) + "\n");
  os << (regressed ? "REGRESSION" : "no regression") << " at p < " << fmt("%g", alpha) << " → "
     << json_out << "\n";
  return regressed ? 3 : 0;
}

}  // namespace walkex::harness::sweep
