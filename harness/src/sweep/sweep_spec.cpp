#include "walkex/harness/sweep/sweep_spec.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/harness/scenario.hpp"

namespace walkex::harness::sweep {
namespace {

/// More runs than any cluster night holds: a sweep this big is a typo (a grid of 10⁹ points).
constexpr std::int64_t kMaxRuns = 1'000'000;

class SpecReader {
 public:
  explicit SpecReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& what) const {
    throw ConfigError(source_, config::lineOf(at), field, what);
  }

  double number(const YAML::Node& n, const std::string& field) const {
    if (!n || !n.IsScalar()) fail(n, field, "expected a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, field, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, field, "expected a finite number, got '" + n.Scalar() + "'");
    return v;
  }

  std::int64_t whole(const YAML::Node& n, const std::string& field, double lo, double hi) const {
    const double v = number(n, field);
    if (v != std::floor(v) || v < lo || v > hi)
      fail(n, field,
           "expected a whole number in [" + config::formatNumber(lo) + ", " +
               config::formatNumber(hi) + "], got " + n.Scalar());
    return static_cast<std::int64_t>(v);
  }

  /// The keys of a distribution's map: each known, each required one present.
  void keys(const YAML::Node& map, const std::string& field, const std::set<std::string>& allowed,
            const std::set<std::string>& required) const {
    if (!map.IsMap()) fail(map, field, "expected a map after the tag");
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, field + "." + k, "unknown key (expected " + list + ")");
      }
    }
    for (const std::string& r : required)
      if (!map[r]) fail(map, field + "." + r, "missing");
  }

  std::vector<std::string> values(const YAML::Node& list, const std::string& field) const {
    if (!list || !list.IsSequence() || list.size() == 0)
      fail(list, field, "expected a non-empty list of values");
    std::vector<std::string> out;
    for (const YAML::Node& v : list) {
      YAML::Emitter e;
      e << YAML::Flow << v;
      out.push_back(e.c_str());
    }
    return out;
  }

  Parameter distribution(const std::string& key, const YAML::Node& n) const {
    Parameter p;
    p.key = key;
    p.line = config::lineOf(n);
    const std::string field = "vary." + key;
    const std::string tag = n.Tag();
    if (tag == "!Uniform") {
      p.kind = Parameter::Kind::kUniform;
      keys(n, field, {"min", "max"}, {"min", "max"});
      p.min = number(n["min"], field + ".min");
      p.max = number(n["max"], field + ".max");
      if (p.min > p.max)
        fail(n, field,
             "expected min ≤ max, got min " + n["min"].Scalar() + " > max " + n["max"].Scalar());
    } else if (tag == "!Gaussian") {
      p.kind = Parameter::Kind::kGaussian;
      keys(n, field, {"mean", "stddev", "min", "max"}, {"mean", "stddev"});
      p.mean = number(n["mean"], field + ".mean");
      p.stddev = number(n["stddev"], field + ".stddev");
      if (p.stddev < 0.0)
        fail(n["stddev"], field + ".stddev",
             "expected a standard deviation ≥ 0, got " + n["stddev"].Scalar());
      if (n["min"] || n["max"]) {
        // Truncated: both ends given, the mean between them.
        if (!n["min"] || !n["max"]) fail(n, field, "a truncated Gaussian takes both min and max");
        p.truncated = true;
        p.min = number(n["min"], field + ".min");
        p.max = number(n["max"], field + ".max");
        if (!(p.min < p.max))
          fail(n, field,
               "expected min < max, got min " + n["min"].Scalar() + ", max " + n["max"].Scalar());
      }
    } else if (tag == "!UniformDiscrete") {
      p.kind = Parameter::Kind::kUniformDiscrete;
      keys(n, field, {"values"}, {"values"});
      p.values = values(n["values"], field + ".values");
    } else {
      fail(n, field,
           "expected a distribution: !Uniform {min, max}, !Gaussian {mean, stddev[, min, max]} "
           "or !UniformDiscrete {values: [...]}" +
               (tag.empty() || tag == "?" ? std::string() : ", got the tag " + tag));
    }
    return p;
  }

 private:
  std::string source_;
};

}  // namespace

const char* Parameter::kindName() const {
  switch (kind) {
    case Kind::kUniform:
      return "uniform";
    case Kind::kGaussian:
      return "gaussian";
    case Kind::kUniformDiscrete:
      return "uniform_discrete";
    case Kind::kGrid:
      return "grid";
  }
  return "?";
}

std::int64_t SweepSpec::gridPoints() const {
  std::int64_t g = 1;
  for (const Parameter& p : parameters)
    if (p.kind == Parameter::Kind::kGrid) g *= static_cast<std::int64_t>(p.values.size());
  return g;
}

namespace {

/// A scenario named in a sweep file: relative to the file, or a name in assets/scenarios.
std::string scenarioFile(const SpecReader& r, const std::string& source, const YAML::Node& n,
                         const std::string& field) {
  const std::filesystem::path given(n.Scalar());
  const std::filesystem::path here = std::filesystem::path(source).parent_path() / given;
  std::error_code ec;  // a name the system refuses (too long, …) is no file here: not a throw
  if (!given.is_absolute() && std::filesystem::exists(here, ec))
    return here.lexically_normal().string();
  try {
    return resolveScenario(n.Scalar(), field);
  } catch (const std::invalid_argument& e) {
    r.fail(n, field, e.what());
  }
}

/// The keys that say how the sweep runs: scenario, samples, seed, seeds, timeout_s, logs.
void readHeader(const SpecReader& r, const YAML::Node& root, SweepSpec& s) {
  static const std::set<std::string> kKeys = {"scenario", "samples", "seed", "seeds", "timeout_s",
                                              "logs",     "set",     "vary", "grid"};
  for (const auto& kv : root)
    if (!kKeys.count(kv.first.Scalar()))
      r.fail(kv.first, kv.first.Scalar(),
             "unknown key (expected scenario, samples, seed, seeds, timeout_s, logs, set, vary, "
             "grid)");
  if (!root["scenario"] || !root["scenario"].IsScalar())
    r.fail(root, "scenario",
           "missing (expected a scenario file, relative to this file, or a name "
           "in assets/scenarios)");
  s.scenario = scenarioFile(r, s.source, root["scenario"], "scenario");
  if (!root["samples"]) r.fail(root, "samples", "missing (expected a whole number ≥ 1)");
  s.samples = r.whole(root["samples"], "samples", 1, static_cast<double>(kMaxRuns));
  if (root["seed"]) s.seed = static_cast<std::uint64_t>(r.whole(root["seed"], "seed", 0, 1e15));
  if (const YAML::Node n = root["seeds"]) {
    if (!n.IsScalar() || (n.Scalar() != "per_sample" && n.Scalar() != "scenario"))
      r.fail(n, "seeds", "expected per_sample or scenario");
    s.per_sample_seeds = n.Scalar() == "per_sample";
  }
  if (root["timeout_s"]) {
    s.timeout_s = r.number(root["timeout_s"], "timeout_s");
    if (!(s.timeout_s > 0.0)) r.fail(root["timeout_s"], "timeout_s", "expected a time > 0 s");
  }
  if (const YAML::Node n = root["logs"]) {
    if (!n.IsScalar() || (n.Scalar() != "all" && n.Scalar() != "none"))
      r.fail(n, "logs", "expected all (every run keeps its log.csv) or none");
    s.keep_logs = n.Scalar() == "all";
  }
}

/// set:, vary:, grid: — each key once over the three.
void readValues(const SpecReader& r, const YAML::Node& root, SweepSpec& s) {
  std::set<std::string> seen;
  const auto each = [&](const char* section, const char* expected, const auto& read) {
    const YAML::Node map = root[section];
    if (!map) return;
    if (!map.IsMap()) r.fail(map, section, expected);
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar(), field = std::string(section) + "." + key;
      if (key.empty()) r.fail(kv.first, field, "expected a key path");
      if (!seen.insert(key).second)
        r.fail(kv.first, field, "given twice (under set:, vary:, grid:)");
      read(key, field, kv.second);
    }
  };
  each("set", "expected a map: key path → value",
       [&](const std::string& key, const std::string& field, const YAML::Node& v) {
         if (v.Tag() == "!Uniform" || v.Tag() == "!Gaussian" || v.Tag() == "!UniformDiscrete")
           r.fail(v, field, "a distribution goes under vary:");
         YAML::Emitter e;
         e << YAML::Flow << v;
         s.constants.push_back({key, e.c_str(), config::lineOf(v)});
       });
  each("vary", "expected a map: key path → distribution",
       [&](const std::string& key, const std::string&, const YAML::Node& v) {
         s.parameters.push_back(r.distribution(key, v));
       });
  each("grid", "expected a map: key path → list of values",
       [&](const std::string& key, const std::string& field, const YAML::Node& v) {
         Parameter p;
         p.key = key;
         p.kind = Parameter::Kind::kGrid;
         p.line = config::lineOf(v);
         p.values = r.values(v, field);
         s.parameters.push_back(std::move(p));
       });
}

/// The run count, without overflow: each grid factor is checked against the limit as it comes.
void checkRunCount(const SweepSpec& s) {
  std::int64_t runs = s.samples;
  for (const Parameter& p : s.parameters) {
    if (p.kind != Parameter::Kind::kGrid) continue;
    if (runs > kMaxRuns / static_cast<std::int64_t>(p.values.size()))
      throw ConfigError(s.source, p.line, "grid." + p.key,
                        "the sweep would hold more than " + std::to_string(kMaxRuns) +
                            " runs (samples × the grid's points)");
    runs *= static_cast<std::int64_t>(p.values.size());
  }
}

/// The scenarios named by a grid or a discrete draw, each resolved like `scenario:`.
void resolveScenarios(const SpecReader& r, const YAML::Node& root, SweepSpec& s) {
  for (Parameter& p : s.parameters) {
    if (p.key != "scenario") continue;
    if (!p.discrete())
      throw ConfigError(s.source, p.line, "vary.scenario",
                        "expected !UniformDiscrete or a grid of scenario files");
    const bool grid = p.kind == Parameter::Kind::kGrid;
    const YAML::Node list = grid ? root["grid"]["scenario"] : root["vary"]["scenario"]["values"];
    for (std::size_t k = 0; k < p.values.size(); ++k)
      p.values[k] = scenarioFile(r, s.source, list[k], grid ? "grid.scenario" : "vary.scenario");
  }
}

}  // namespace

SweepSpec parseSweepSpec(const std::string& text, const std::string& source) {
  const YAML::Node root = config::loadMap(text, source);
  const SpecReader r(source);
  SweepSpec s;
  s.source = source;
  s.name = std::filesystem::path(source).stem().string();
  readHeader(r, root, s);
  readValues(r, root, s);
  checkRunCount(s);
  resolveScenarios(r, root, s);
  return s;
}

SweepSpec loadSweepSpec(const std::string& path) {
  return parseSweepSpec(config::readFileText(path), path);
}

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const auto whole = [&](const std::string& part) -> long long {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos ||
        part.size() > 9)
      throw std::invalid_argument("--shard: expected K/N with 0 ≤ K < N, got '" + text + "'");
    return std::stoll(part);
  };
  if (slash == std::string::npos)
    throw std::invalid_argument("--shard: expected K/N with 0 ≤ K < N, got '" + text + "'");
  const long long k = whole(text.substr(0, slash)), n = whole(text.substr(slash + 1));
  if (n < 1 || k >= n)
    throw std::invalid_argument(
        "--shard: expected K/N with 0 ≤ K < N (shards are numbered from "
        "0, as Slurm's array task ids), got '" +
        text + "'");
  return {static_cast<int>(k), static_cast<int>(n)};
}

}  // namespace walkex::harness::sweep
