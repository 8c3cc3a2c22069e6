// Where CAN frames go: a real bus (SocketCAN), a UDP bridge (cannelloni), or the in-process bus
// of the simulation. Time is the transport's own clock: wall-clock for the first two, the
// simulation's for the in-process bus.
#pragma once

#include "walkex/can/frame.hpp"

namespace walkex::can {

enum class BusState { kErrorActive, kErrorPassive, kBusOff };
const char* toString(BusState s);

class Transport {
 public:
  virtual ~Transport() = default;
  /// Queues a frame for its bus (frame.bus). False when it cannot be sent (bus-off, full).
  virtual bool send(const Frame& frame) = 0;
  /// The next received frame, waiting at most until `deadline` (the transport's clock). False
  /// when none arrived by then.
  virtual bool receive(Frame& out, double deadline) = 0;
  virtual BusState state(int bus) const = 0;
  virtual double now() const = 0;
};

}  // namespace walkex::can
