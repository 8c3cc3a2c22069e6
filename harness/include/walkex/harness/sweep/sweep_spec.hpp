// A sweep file (assets/sweeps/*.yaml): a base scenario, how many samples, a master seed, and the
// scenario keys that vary — Drake-style distributions (`!Uniform {min, max}`, `!Gaussian {mean,
// stddev[, min, max]}`, `!UniformDiscrete {values: […]}`) under `vary:`, and lists whose
// cartesian product is walked under `grid:` (docs/sweep.md). Every error names the file, the line
// and the field; nothing about a sweep is written before its file has been read and every sample
// it defines has been checked.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace walkex::harness::sweep {

/// One key that varies, and how.
struct Parameter {
  enum class Kind { kUniform, kGaussian, kUniformDiscrete, kGrid };
  std::string key;  ///< a scenario key ("reference.speed_mps"), "terrain.…", "controller.…",
                    ///< "planner.…", or "scenario" (the base scenario itself)
  Kind kind = Kind::kUniform;
  int line = 0;                 ///< in the sweep file
  double min = 0.0, max = 0.0;  ///< Uniform; Gaussian's truncation when `truncated`
  double mean = 0.0, stddev = 0.0;
  bool truncated = false;
  /// UniformDiscrete and grid: each value as YAML text ("0.2", "wbc", "[1, 2]").
  std::vector<std::string> values;

  bool discrete() const { return kind == Kind::kUniformDiscrete || kind == Kind::kGrid; }
  const char* kindName() const;
};

struct SweepSpec {
  std::string source;        ///< the sweep file's path
  std::string name;          ///< its stem
  std::string scenario;      ///< the base scenario, resolved (a file, or a name in assets)
  std::int64_t samples = 0;  ///< draws per grid point
  std::uint64_t seed = 0;    ///< the master seed
  /// true: each sample's scenario seed (terrain, sensor noise) is drawn from (seed, index);
  /// false: the scenario's own seed, unless `seed` is varied.
  bool per_sample_seeds = true;
  double timeout_s = 600.0;           ///< wall-time limit of one run
  std::vector<Parameter> parameters;  ///< vary: then grid:, in file order
  /// `set:`: values every sample takes over the base scenario's (key, YAML text, line).
  struct Constant {
    std::string key, value;
    int line = 0;
  };
  std::vector<Constant> constants;
  /// Whether each run keeps its log.csv (`logs: all`); by default only run.json is kept, and a
  /// sample's replay command writes its log.
  bool keep_logs = false;

  std::int64_t gridPoints() const;
  std::int64_t total() const { return samples * gridPoints(); }
};

/// Reads a sweep file; ConfigError "<file>:<line>: <field>: …" for anything it does not expect.
/// Does not check that the keys exist in the scenario: sweepSamples() does, on every sample.
SweepSpec loadSweepSpec(const std::string& path);
SweepSpec parseSweepSpec(const std::string& text, const std::string& source);

/// "K/N" → {K, N} with 0 ≤ K < N; invalid_argument naming --shard otherwise.
struct Shard {
  int index = 0, count = 1;
  bool has(std::int64_t sample) const { return sample % count == index; }
};
Shard parseShard(const std::string& text);

}  // namespace walkex::harness::sweep
