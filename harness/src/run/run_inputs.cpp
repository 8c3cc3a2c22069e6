#include "run_inputs.hpp"

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/common/sha256.hpp"

namespace walkex::harness {

void RunInputs::addFile(const std::string& kind, const std::string& path) {
  files_[kind] = {{"path", path}, {"sha256", sha256Hex(config::readFileText(path))}};
}

}  // namespace walkex::harness
