// A sweep's samples: sample i is a pure function of (the master seed, i) — not of the sample
// count, the shard or the number of workers — and becomes a folder of flattened files
// (runs/<i>/scenario.yaml with its terrain.yaml, and controller.yaml / planner.yaml where it
// names one) that `walkex run runs/<i>/scenario.yaml` reproduces bit for bit.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "walkex/harness/pass_limit.hpp"
#include "walkex/harness/sweep/sweep_spec.hpp"

namespace walkex::harness::sweep {

struct Sample {
  std::int64_t index = 0;
  /// Each parameter's value as YAML text, in the spec's order (numbers in their shortest exact
  /// form: the text reads back as the drawn double).
  std::vector<std::pair<std::string, std::string>> values;
  std::uint64_t seed = 0;  ///< the scenario's seed in this sample
  std::string scenario;    ///< the base scenario file of this sample
  std::string family;      ///< the base scenario's name: results are compared per family
  std::map<std::string, PassLimit> limits;  ///< the scenario's pass limits
  /// The files it was made from (scenario, terrain spec, controller.yaml, planner.yaml).
  std::vector<std::string> sources;
  /// File name in the run folder → its text (scenario.yaml first).
  std::vector<std::pair<std::string, std::string>> files;

  /// "reference.speed_mps=0.43 terrain.features[0].height=0.12"
  std::string label() const;
};

/// Draws sample `index`'s values (no files yet).
Sample drawSample(const SweepSpec& spec, std::int64_t index);
/// Fills `s.files`: the base scenario with the sample's values over it, its terrain spec (and
/// controller.yaml, planner.yaml when varied or named) copied beside it, each with those values
/// over it. Then reads every file as `walkex run` will, so that a key the scenario does not take
/// or a value out of its range fails here with the sweep file's line, before any run starts.
void flattenSample(const SweepSpec& spec, Sample& s);

/// Every sample of the shard, drawn, flattened and checked.
std::vector<Sample> sweepSamples(const SweepSpec& spec, const Shard& shard);

}  // namespace walkex::harness::sweep
