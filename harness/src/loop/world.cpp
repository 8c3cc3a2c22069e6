#include "walkex/harness/world.hpp"

#include "walkex/model/load.hpp"

namespace walkex::harness {

World::World(const Scenario& scenario, std::uint64_t s, bool with_twin)
    : seed(s),
      machine(model::loadMachineConfig(model::defaultMachinePath())),
      model(model::loadModel(model::defaultUrdfPath(), machine)),
      terrain_spec(terrain::loadTerrainSpec(scenario.terrain_path, scenario.terrain_overrides)),
      terrain(terrain::generate(terrain_spec, seed)),
      start(settleStanding(model, terrain)) {
  twin_options.sensors.seed = seed;
  if (!with_twin) return;
  twin = std::make_unique<twin::TwinInterface>(model, machine, terrain, twin_options);
  twin->reset(start.q, Eigen::VectorXd::Zero(model.nu()), &start.efforts);
}

std::unique_ptr<World> makeWorld(const Scenario& scenario, std::uint64_t seed, bool with_twin) {
  return std::make_unique<World>(scenario, seed, with_twin);
}

}  // namespace walkex::harness
