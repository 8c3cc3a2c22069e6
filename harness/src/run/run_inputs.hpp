// run.json's "configuration": every configuration file a run read, with its values after
// defaults (walked from the same field lists the readers use, common/config/json_writer.hpp),
// and the SHA-256 of every input file, so that a result can be traced to what made it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "walkex/common/config/json_writer.hpp"

namespace walkex::harness {

class RunInputs {
 public:
  /// A configuration file of kind `kind` ("scenario", "controller", …) read from `path`.
  template <class Config>
  void add(const std::string& kind, const std::string& path, const Config& config) {
    values_[kind] = config::effectiveConfig(config);
    addFile(kind, path);
  }
  /// An input file that is not configuration (the URDF, a saved plan): its hash alone.
  void addFile(const std::string& kind, const std::string& path);
  /// {"files": {kind: {"path", "sha256"}}, "values": {kind: {…}}}
  nlohmann::json json() const { return {{"files", files_}, {"values", values_}}; }

 private:
  nlohmann::json files_ = nlohmann::json::object();
  nlohmann::json values_ = nlohmann::json::object();
};

struct Scenario;
struct World;
/// The inputs of the scenario's world: the scenario, its terrain, the machine and its URDF.
RunInputs worldInputs(const Scenario& sc, const World& w);

}  // namespace walkex::harness
