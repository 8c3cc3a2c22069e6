#include "walkex/harness/world.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "walkex/model/load.hpp"

namespace walkex::harness {
namespace {

StandingStart settle(const Scenario& sc, const model::Model& model, const terrain::Terrain& t) {
  const StartPose pose{sc.start.x_m, sc.start.y_m, sc.start.yaw_deg * M_PI / 180.0};
  try {
    return settleStanding(model, t, pose);
  } catch (const std::out_of_range& e) {
    throw ConfigError(sc.source, sc.start.line, "start",
                      std::string("expected a start on the terrain: ") + e.what());
  }
}

}  // namespace

World::World(const Scenario& scenario, std::uint64_t s, bool with_twin)
    : seed(s),
      machine(model::loadMachineConfig(model::defaultMachinePath())),
      model(model::loadModel(model::defaultUrdfPath(), machine)),
      sensors(model::loadSensorConfig(model::defaultSensorPath())),
      twin_machine(twin::buildTwinMachine(model, machine, sensors, scenario.twin, scenario.source)),
      terrain_spec(terrain::loadTerrainSpec(scenario.terrain_path, scenario.terrain_overrides)),
      terrain(terrain::generate(terrain_spec, seed)),
      // The twin's machine settles: it is the one standing on the terrain.
      start(settle(scenario, twin_machine.model, terrain)) {
  twin_options.sensors.seed = seed;
  twin_options.sensors.config = twin_machine.sensors;
  twin_options.actuators = twin_machine.actuators;
  if (!with_twin) return;
  twin = std::make_unique<twin::TwinInterface>(twin_machine.model, twin_machine.machine, terrain,
                                               twin_options);
  twin->reset(start.q, Eigen::VectorXd::Zero(model.nu()), &start.efforts, &start.soil);
}

std::unique_ptr<World> makeWorld(const Scenario& scenario, std::uint64_t seed, bool with_twin) {
  return std::make_unique<World>(scenario, seed, with_twin);
}

}  // namespace walkex::harness
