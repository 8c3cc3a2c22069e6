// libFuzzer target for the files a user writes: machine.yaml and sensors.yaml through the typed
// configuration, a terrain spec, and the URDF through its pre-parse and the model build. The
// first byte picks which; the rest is the file's text. Every input must either load or throw
// the project's own error (ConfigError, ModelError): no crash, hang or sanitizer report. Seeded
// with the shipped assets (tests/fuzz/run_fuzz.sh); in CI it runs 60 s.
#include <cstddef>
#include <cstdint>
#include <string>

#include "walkex/common/config/field.hpp"
#include "walkex/model/errors.hpp"
#include "walkex/model/load.hpp"
#include "walkex/model/machine_config.hpp"
#include "walkex/model/sensor_config.hpp"
#include "walkex/terrain/terrain_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace walkex;
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 4) {
      case 0:
        model::parseMachineConfig(text, "fuzz/machine.yaml");
        break;
      case 1:
        model::parseSensorConfig(text, "fuzz/sensors.yaml");
        break;
      case 2:
        terrain::parseTerrainSpec(text, "fuzz/terrain.yaml");
        break;
      default:
        model::buildModel(text, "fuzz/heap.urdf", nullptr);
        break;
    }
  } catch (const ConfigError&) {
  } catch (const model::ModelError&) {
  }
  return 0;
}
