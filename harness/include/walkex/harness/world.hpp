// The world a scenario runs in: the nominal machine model (what the controller, estimator and
// planner assume), the twin's own machine (the nominal one varied by the scenario's `twin:`), the
// terrain (truth and map) generated from the scenario's spec and seed, the
// machine settled standing on it, and the twin holding it there. One function builds it for
// `walkex run`, `walkex ecu-sim` and the sweeps, so they all start from the same place.
//
// Not copyable or movable: the twin keeps references to the model and the terrain.
#pragma once

#include <cstdint>
#include <memory>

#include "walkex/harness/scenario.hpp"
#include "walkex/harness/standing_start.hpp"
#include "walkex/model/machine_config.hpp"
#include "walkex/model/model.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/twin_interface.hpp"
#include "walkex/twin/twin_machine.hpp"

namespace walkex::harness {

struct World {
  World(const Scenario& scenario, std::uint64_t seed, bool with_twin);
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  std::uint64_t seed;
  /// The nominal machine: what the controller, estimator and planner assume.
  model::MachineConfig machine;
  model::Model model;
  model::SensorConfig sensors;
  /// The machine the twin simulates: the nominal one unless the scenario's `twin:` says otherwise.
  twin::TwinMachine twin_machine;
  terrain::TerrainSpec terrain_spec;
  terrain::Terrain terrain;
  StandingStart start;
  twin::TwinOptions twin_options;  ///< the twin's: its sensors are twin_machine.sensors
  /// Reset to the standing start, its actuators holding the machine (null for a world built
  /// without one: `walkex plan` needs the start only).
  std::unique_ptr<twin::TwinInterface> twin;
};

/// The scenario's world at `seed` (the scenario's own seed unless a run overrides it).
std::unique_ptr<World> makeWorld(const Scenario& scenario, std::uint64_t seed,
                                 bool with_twin = true);

}  // namespace walkex::harness
