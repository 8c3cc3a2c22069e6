// SocketCAN: one raw CAN socket per bus interface (e.g. can0, can1), non-blocking with poll(),
// an error-frame filter for bus-off, controller, protocol and restarted errors, kernel receive
// stamps (SO_TIMESTAMPING, falling back to SO_TIMESTAMP), and the interfaces' state and restart
// through libsocketcan. Where the kernel has no AF_CAN (as on the development machines) the
// constructor throws SocketCanUnavailable.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

#include "walkex/can/transport.hpp"

namespace walkex::can {

struct SocketCanUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Whether socket(PF_CAN, SOCK_RAW, CAN_RAW) works here; `why` says what failed.
bool socketCanAvailable(std::string* why = nullptr);

class SocketCanTransport final : public Transport {
 public:
  explicit SocketCanTransport(const std::array<std::string, 2>& interfaces);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  bool send(const Frame& frame) override;
  bool receive(Frame& out, double deadline) override;
  BusState state(int bus) const override;
  double now() const override;
  /// Restarts a bus-off interface (libsocketcan; needs CAP_NET_ADMIN). False when refused.
  bool restart(int bus);

 private:
  std::array<std::string, 2> names_;
  std::array<int, 2> fd_{-1, -1};
  std::array<BusState, 2> state_{BusState::kErrorActive, BusState::kErrorActive};
};

}  // namespace walkex::can
