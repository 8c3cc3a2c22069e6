// A scenario's `faults:` (scenario_faults.hpp) put on the twin at their times: each fault's hook
// is called when it starts and undone when it ends, so a fault leaves nothing behind.
#pragma once

#include <string>
#include <vector>

#include "walkex/harness/scenario_faults.hpp"
#include "walkex/model/model.hpp"
#include "walkex/twin/twin_interface.hpp"

namespace walkex::harness {

class FaultSchedule {
 public:
  /// Names resolved against the model; ConfigError "<source>:<line>: faults[i].<key>: …" for a
  /// joint or sensor the machine does not have, or an encoder offset on a joint without one.
  FaultSchedule(const model::Model& model, const std::vector<TimedFault>& faults,
                const std::string& source);
  /// Before the tick at t.
  void apply(double t, twin::TwinInterface& twin);

 private:
  enum class Sensor { kJoint, kChassisImu, kCabinImu, kGnss };
  struct Entry {
    TimedFault fault;
    int joint = -1;
    Sensor sensor = Sensor::kJoint;
    bool active = false;
  };
  static void set(const Entry& e, bool on, twin::TwinInterface& twin);
  std::vector<Entry> entries_;
};

}  // namespace walkex::harness
