// A classic CAN frame as the codec and the transports exchange it.
#pragma once

#include <array>
#include <cstdint>

namespace walkex::can {

struct Frame {
  std::uint32_t id = 0;     ///< 11-bit standard identifier (29-bit when `extended`)
  std::uint8_t length = 0;  ///< data length, 0–8
  std::array<std::uint8_t, 8> data{};
  bool extended = false;
  double stamp = 0.0;   ///< receive (or send) time, s
  int bus = 0;          ///< which bus it travels on (0 legs + wheels, 1 arm)
  bool remote = false;  ///< a remote request (RTR): `length` is its DLC, no data
  bool error = false;   ///< an error frame (candump: id with CAN_ERR_FLAG, 0x20000000): its
                        ///< class bits in `id`, its details in `data`
};

/// Worst-case bits on the wire with bit stuffing and the inter-frame space (DEPENDENCIES.md):
/// 11-bit id 55 + 10·n, 29-bit 80 + 10·n.
inline int worstCaseBits(int length, bool extended) { return (extended ? 80 : 55) + 10 * length; }

}  // namespace walkex::can
