#include "walkex/harness/sweep/sample.hpp"
#include "walkex/harness/fault_schedule.hpp"
#include "walkex/model/load.hpp"
#include "walkex/twin/twin_machine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include <yaml-cpp/yaml.h>
#include <boost/math/distributions/normal.hpp>

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/control/controller_config.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/plan/planner_config.hpp"
#include "walkex/terrain/terrain_spec.hpp"

namespace walkex::harness::sweep {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

/// The one random word of (master seed, sample, key): a parameter's draw does not depend on the
/// others', so adding a parameter to a sweep leaves the others' values as they were.
std::uint64_t word(std::uint64_t seed, std::int64_t index, const std::string& key) {
  return splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(index) ^ splitmix64(fnv1a(key))));
}

/// In (0, 1): the open interval the normal quantile needs.
double unit(std::uint64_t w) { return (static_cast<double>(w >> 11) + 0.5) * 0x1p-53; }

std::string drawValue(const Parameter& p, std::int64_t index, std::int64_t grid_point,
                      std::uint64_t seed) {
  const double u = unit(word(seed, index, p.key));
  switch (p.kind) {
    case Parameter::Kind::kUniform:
      return config::formatNumber(p.min + (p.max - p.min) * u);
    case Parameter::Kind::kGaussian: {
      if (p.stddev == 0.0) return config::formatNumber(p.mean);
      const boost::math::normal_distribution<double> normal(p.mean, p.stddev);
      if (!p.truncated) return config::formatNumber(boost::math::quantile(normal, u));
      // Truncated by the inverse CDF on [F(min), F(max)]: one draw, however far out the ends.
      const double lo = boost::math::cdf(normal, p.min), hi = boost::math::cdf(normal, p.max);
      if (!(hi > lo)) return config::formatNumber(std::clamp(p.mean, p.min, p.max));
      const double v = boost::math::quantile(normal, lo + (hi - lo) * u);
      return config::formatNumber(std::clamp(v, p.min, p.max));
    }
    case Parameter::Kind::kUniformDiscrete:
      return p.values[std::min(p.values.size() - 1,
                               static_cast<std::size_t>(u * static_cast<double>(p.values.size())))];
    case Parameter::Kind::kGrid:
      return p.values[static_cast<std::size_t>(grid_point)];
  }
  return {};
}

std::string emit(const YAML::Node& n, const std::string& header) {
  YAML::Emitter e;
  e << n;
  return header + e.c_str() + "\n";
}

/// The sample's values split by the file they go over.
struct Overrides {
  std::vector<config::Override> scenario, terrain, controller, planner;
};

}  // namespace

std::string Sample::label() const {
  std::string s;
  for (const auto& [key, value] : values) {
    std::string shown = value;
    if (key == "scenario") {
      shown = std::filesystem::path(value).stem().string();
    } else {
      // Four significant digits: a name to read; the exact value is in scenario.yaml.
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (end && *end == '\0' && end != value.c_str()) {
        char b[32];
        std::snprintf(b, sizeof b, "%.4g", v);
        shown = b;
      }
    }
    s += (s.empty() ? "" : " ") + key + "=" + shown;
  }
  return s;
}

Sample drawSample(const SweepSpec& spec, std::int64_t index) {
  Sample s;
  s.index = index;
  s.scenario = spec.scenario;
  // The grid point: a mixed-radix digit per grid parameter, the first one fastest.
  std::int64_t rest = index % spec.gridPoints();
  for (const Parameter& p : spec.parameters) {
    std::int64_t digit = 0;
    if (p.kind == Parameter::Kind::kGrid) {
      const auto n = static_cast<std::int64_t>(p.values.size());
      digit = rest % n;
      rest /= n;
    }
    s.values.emplace_back(p.key, drawValue(p, index, digit, spec.seed));
    if (p.key == "scenario") s.scenario = s.values.back().second;
  }
  s.family = std::filesystem::path(s.scenario).stem().string();
  s.seed = word(spec.seed, index, "seed") >> 20;  // < 2^44: within a scenario's seed range
  return s;
}

namespace {

/// A value a sample gives over a file's, and where in the sweep file it came from.
struct Given {
  std::string key, value, field;
  int line;
};

/// The constants first, then the drawn values.
std::vector<Given> givenValues(const SweepSpec& spec, const Sample& s) {
  std::vector<Given> all;
  for (const SweepSpec::Constant& c : spec.constants)
    all.push_back({c.key, c.value, "set." + c.key, c.line});
  for (std::size_t k = 0; k < s.values.size(); ++k) {
    const Parameter& p = spec.parameters[k];
    all.push_back({s.values[k].first, s.values[k].second,
                   (p.kind == Parameter::Kind::kGrid ? "grid." : "vary.") + p.key, p.line});
  }
  return all;
}

Overrides splitByFile(const std::vector<Given>& all) {
  Overrides o;
  for (const Given& g : all) {
    if (g.key == "scenario") continue;
    config::Override ov{g.key, g.value, g.key + "=" + g.value};
    const auto under = [&](const std::string& prefix, std::vector<config::Override>& to) {
      if (g.key.rfind(prefix, 0) != 0) return false;
      ov.path.erase(0, prefix.size());
      to.push_back(ov);
      return true;
    };
    if (!under("terrain.", o.terrain) && !under("controller.", o.controller) &&
        !under("planner.", o.planner))
      o.scenario.push_back(ov);
  }
  return o;
}

/// The scenario's twin: block and faults: list against the nominal machine (loaded once).
void checkAgainstMachine(const Scenario& sc) {
  struct Nominal {
    model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
    model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
    model::SensorConfig sensors = model::loadSensorConfig(model::defaultSensorPath());
  };
  static const Nominal n;
  if (!sc.twin.empty()) twin::buildTwinMachine(n.model, n.machine, n.sensors, sc.twin, sc.source);
  FaultSchedule(n.model, sc.faults, sc.source);
}

/// Makes one sample's files: each read with its values over it as `walkex run` will read it
/// (an error names the sweep file's line of the value it came from), then written out.
class Flattener {
 public:
  Flattener(const SweepSpec& spec, Sample& s)
      : spec_(spec), s_(s), all_(givenValues(spec, s)), o_(splitByFile(all_)) {
    header_ = "# walkex sweep " + spec.name + ", sample " + std::to_string(s.index) +
              (s.values.empty() ? "" : ": ") + s.label() + "\n";
  }

  void run() {
    const bool seed_given =
        std::any_of(all_.begin(), all_.end(), [](const Given& g) { return g.key == "seed"; });
    if (spec_.per_sample_seeds && !seed_given)
      o_.scenario.push_back({"seed", std::to_string(s_.seed), ""});
    const std::string text = config::readFileText(s_.scenario);
    Scenario parsed;
    attributed([&] { parsed = parseScenario(text, s_.scenario, o_.scenario); });
    s_.seed = parsed.seed;
    s_.limits = parsed.pass;
    YAML::Node scenario = config::loadMap(text, s_.scenario);
    config::applyOverrides(scenario, o_.scenario, s_.scenario);
    s_.sources = {s_.scenario};
    s_.files = {{"scenario.yaml", ""}};
    copy(parsed.terrain_path, o_.terrain, "terrain.yaml", [&](const std::string& t) {
      terrain::parseTerrainSpec(t, parsed.terrain_path, o_.terrain);
    });
    scenario["terrain"] = "terrain.yaml";
    if (!o_.controller.empty() || !parsed.controller_config_path.empty()) {
      const std::string from = parsed.controller_config_path.empty()
                                   ? control::defaultControllerPath()
                                   : parsed.controller_config_path;
      copy(from, o_.controller, "controller.yaml",
           [&](const std::string& t) { control::parseControllerConfig(t, from, o_.controller); });
      scenario["controller_config"] = "controller.yaml";
    }
    if (!o_.planner.empty() || !parsed.planner_config_path.empty()) {
      const std::string from = parsed.planner_config_path.empty() ? plan::defaultPlannerPath()
                                                                  : parsed.planner_config_path;
      copy(from, o_.planner, "planner.yaml",
           [&](const std::string& t) { plan::parsePlannerConfig(t, from, o_.planner); });
      scenario["planner_config"] = "planner.yaml";
    }
    // The twin's own description where it has one: where the original scenario's folder put it.
    if (!parsed.twin.urdf_path.empty()) scenario["twin"]["urdf"] = parsed.twin.urdf_path;
    if (!parsed.twin.machine_path.empty()) scenario["twin"]["machine"] = parsed.twin.machine_path;
    // Names only the machine knows (links, joints, sensors), checked now, not when it runs.
    attributed([&] { checkAgainstMachine(parsed); });
    s_.files[0].second = emit(scenario, header_ + "# from " + s_.scenario + "\n");
  }

 private:
  void attributed(const std::function<void()>& step) const {
    try {
      step();
    } catch (const ConfigError& e) {
      for (const Given& g : all_) {
        // Named by its override, or (a check against the machine) by the field it set or is in.
        const std::string& f = e.field();
        const bool named = std::string(e.what()).find(g.key + "=" + g.value) != std::string::npos;
        const bool field = !f.empty() && (g.key.rfind(f, 0) == 0 || f.rfind(g.key, 0) == 0);
        if (!named && !field) continue;
        throw ConfigError(
            spec_.source, g.line, g.field,
            "sample " + std::to_string(s_.index) + " (" + g.key + "=" + g.value + "): " + e.what());
      }
      throw;
    }
  }

  /// A file beside the scenario: read and checked with its values, then written with them.
  void copy(const std::string& from, const std::vector<config::Override>& over,
            const std::string& as, const std::function<void(const std::string&)>& check) {
    const std::string text = config::readFileText(from);
    s_.sources.push_back(from);
    attributed([&] { check(text); });
    YAML::Node n = config::loadMap(text, from);
    config::applyOverrides(n, over, from);
    s_.files.emplace_back(as, emit(n, header_ + "# from " + from + "\n"));
  }

  const SweepSpec& spec_;
  Sample& s_;
  std::vector<Given> all_;
  Overrides o_;
  std::string header_;
};

}  // namespace

void flattenSample(const SweepSpec& spec, Sample& s) { Flattener(spec, s).run(); }

std::vector<Sample> sweepSamples(const SweepSpec& spec, const Shard& shard) {
  std::vector<Sample> out;
  for (std::int64_t i = 0; i < spec.total(); ++i) {
    if (!shard.has(i)) continue;
    Sample s = drawSample(spec, i);
    flattenSample(spec, s);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace walkex::harness::sweep
