#include "run_inputs.hpp"

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/common/sha256.hpp"
#include "walkex/harness/world.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness {

void RunInputs::addFile(const std::string& kind, const std::string& path) {
  files_[kind] = {{"path", path}, {"sha256", sha256Hex(config::readFileText(path))}};
}

RunInputs worldInputs(const Scenario& sc, const World& w) {
  RunInputs inputs;
  inputs.add("scenario", sc.source, sc);
  inputs.add("terrain", sc.terrain_path, w.terrain_spec);
  inputs.add("machine", w.machine.source, w.machine);
  inputs.addFile("urdf", model::defaultUrdfPath());
  // The twin's own description, where the scenario gives it one.
  if (!sc.twin.urdf_path.empty()) inputs.addFile("twin_urdf", sc.twin.urdf_path);
  if (!sc.twin.machine_path.empty())
    inputs.add("twin_machine", sc.twin.machine_path, w.twin_machine.machine);
  return inputs;
}

}  // namespace walkex::harness
