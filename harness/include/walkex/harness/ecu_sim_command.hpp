// `walkex ecu-sim --bus udp:ADDR:PORT [--scenario FILE] [--seed N]`: the digital twin behind the
// EcuEmulator in another process, advancing in wall-clock time (physics at 1 kHz on absolute
// deadlines), answering on the bus like the machine's ECUs — feedback, IMUs, GNSS, machine state,
// heartbeats — with the machine-side watchdog. The field runner's rehearsal partner.
//
// It stops on SIGINT / SIGTERM or after --duration, then writes truth.csv (the twin's state at
// 100 Hz against CLOCK_MONOTONIC, what the rehearsal is judged on) and ecu.json (the ECU's state
// changes, each safe state with its delay after the last valid command; pacing figures).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace walkex::harness {

struct EcuSimCommand {
  std::string bus = "udp:127.0.0.1:29000";
  std::string scenario_path;  ///< terrain and seed; empty: assets/scenarios/stand_flat.yaml
  std::int64_t seed = -1;     ///< < 0: the scenario's
  double duration_s = 0.0;    ///< 0: until SIGINT / SIGTERM
  double watchdog_s =
      0.05;  ///< the machine-side watchdog (no valid command for this long → safe state)
  std::string out_dir = "ecu_sim_out";
  double spin_s = 0.0005;  ///< wake this long before each physics step and poll (PeriodicDeadlines)
  bool progress = true;    ///< state changes and a line per 10 s on stderr
  /// Injected faults, for rehearsing the field runner's refusals and stops:
  /// "encoder-offset:JOINT:VALUE" (that joint's encoder reads VALUE rad or m more than the joint
  /// is), "estop-at:SECONDS" (the operator panel presses the e-stop that long after the ECUs
  /// first armed, and keeps it pressed).
  std::vector<std::string> faults;
};

/// Runs until stopped; returns ecu.json's content. Throws on bad inputs (nothing written then).
nlohmann::json runEcuSim(const EcuSimCommand& cmd);

}  // namespace walkex::harness
