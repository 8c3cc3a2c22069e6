// Which CAN bus a field process talks on: `udp:ADDR:PORT` (cannelloni's UDP format; a lab bridge
// or `walkex ecu-sim`) or `socketcan:IF0[,IF1]` (the machine's two buses). Parsed with errors that
// name the field and what was expected.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "walkex/can/transport.hpp"

namespace walkex::harness {

struct BusSpec {
  enum class Kind { kUdp, kSocketCan } kind = Kind::kUdp;
  std::string address = "127.0.0.1";
  int port = 29000;  ///< the controller receives bus 0 on port, bus 1 on port + 2; the machine on
                     ///< port + 1, + 3
  std::array<std::string, 2> interfaces;  ///< SocketCAN: bus 0, bus 1
  std::string text;                       ///< as given
};

/// "udp:127.0.0.1:29000", "socketcan:can0,can1"; "socketcan:can0" means can0 and can1 (the
/// trailing number + 1). Throws std::invalid_argument saying what was expected.
BusSpec parseBusSpec(const std::string& text);

enum class BusSide { kController, kMachine };
/// Opens it for one side. SocketCAN throws can::SocketCanUnavailable where the kernel has no
/// AF_CAN.
std::unique_ptr<can::Transport> openBus(const BusSpec& spec, BusSide side);

}  // namespace walkex::harness
