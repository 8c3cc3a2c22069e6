// `walkex run --bus inproc|udp`: the controller talks to the machine's ECUs through the codec,
// a network (the in-process one with arbitration and bit times, or two loopback UDP socket pairs
// in cannelloni's format, what a lab bridge carries) and the ECU emulator in front of the twin.
// With --bus none the controller talks to the twin directly.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "../streamed_file.hpp"
#include "walkex/can/can_interface.hpp"
#include "walkex/can/cannelloni.hpp"
#include "walkex/can/ecu_emulator.hpp"
#include "walkex/can/fault_injection.hpp"
#include "walkex/can/inprocess_bus.hpp"
#include "walkex/harness/run_command.hpp"
#include "walkex/harness/world.hpp"

namespace walkex::harness {

class BusRig {
 public:
  /// Throws std::invalid_argument for a --bus other than none, inproc, udp. The in-process
  /// network's traffic goes to out_dir/can.log as it happens.
  BusRig(const RunCommand& cmd, World& world, const std::string& out_dir);
  BusRig(const BusRig&) = delete;
  BusRig& operator=(const BusRig&) = delete;

  bool overBus() const { return over_bus_; }
  /// What the controller talks to: the bus interface, or the twin itself.
  interface::RobotInterface& robot();
  /// Before the tick at time t: the commanded comms cut (--bus-outage).
  void beforeTick(double t);
  /// After the tick's write: counts the link's state.
  void afterWrite();
  /// bus, faults, frames dropped, link ticks, the outage's timeline, utilisation.
  void describe(nlohmann::json& run) const;
  /// Whether there is a can.log: the in-process network's traffic.
  bool hasCanLog() const { return over_bus_ && !over_udp_; }
  /// can.log (candump -l format) complete, under its name.
  void commitCanLog() {
    if (can_log_) can_log_->commit();
  }

 private:
  const RunCommand& cmd_;
  World& world_;
  bool over_udp_, over_bus_;
  std::unique_ptr<can::UdpTransport> udp_controller_, udp_ecu_;
  can::InProcessNetwork network_;
  std::unique_ptr<can::FaultyTransport> controller_link_, ecu_link_;
  std::unique_ptr<can::MessageSet> message_set_;
  std::unique_ptr<can::EcuEmulator> ecu_;
  std::unique_ptr<can::CanInterface> interface_;
  std::unique_ptr<StreamedFile> can_log_;
  int link_ticks_[3] = {0, 0, 0};  // normal, degraded, safe stop
  double last_tick_ = 0.0, last_sent_before_cut_ = -1.0;
};

}  // namespace walkex::harness
