// libFuzzer target for the files a user writes: machine.yaml, sensors.yaml, controller.yaml,
// planner.yaml, scenarios and sweep files through the typed configuration, a terrain spec, and the
// URDF through its pre-parse and the model build. The first byte picks which; the rest is the
// file's text. Every input must either load or throw the project's own error (ConfigError,
// ModelError): no crash, hang or sanitizer report. Seeded with the shipped assets
// (tests/fuzz/run_fuzz.sh); in CI it runs 60 s.
#include <cstddef>
#include <cstdint>
#include <string>

#include "walkex/common/config/field.hpp"
#include "walkex/control/controller_config.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/sweep/sweep_spec.hpp"
#include "walkex/model/errors.hpp"
#include "walkex/model/load.hpp"
#include "walkex/model/machine_config.hpp"
#include "walkex/model/sensor_config.hpp"
#include "walkex/plan/planner_config.hpp"
#include "walkex/terrain/terrain_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace walkex;
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 8) {
      case 0:
        model::parseMachineConfig(text, "fuzz/machine.yaml");
        break;
      case 1:
        model::parseSensorConfig(text, "fuzz/sensors.yaml");
        break;
      case 2:
        terrain::parseTerrainSpec(text, "fuzz/terrain.yaml");
        break;
      case 3:
        model::buildModel(text, "fuzz/heap.urdf", nullptr);
        break;
      case 4:
        control::parseControllerConfig(text, "fuzz/controller.yaml");
        break;
      case 5:
        plan::parsePlannerConfig(text, "fuzz/planner.yaml");
        break;
      case 7:
        harness::sweep::parseSweepSpec(text, std::string(WALKEX_FUZZ_ASSETS) + "/sweeps/fuzz.yaml");
        break;
      default:
        // A scenario names its other files; those it finds are the shipped ones (their paths
        // resolve against the assets), so a fuzzed scenario is read as a user's would be.
        harness::parseScenario(text, std::string(WALKEX_FUZZ_ASSETS) + "/scenarios/fuzz.yaml");
        break;
    }
  } catch (const ConfigError&) {
  } catch (const model::ModelError&) {
  }
  return 0;
}
