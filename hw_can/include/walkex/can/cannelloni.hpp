// cannelloni's UDP format, version 2 (so that a lab PC running cannelloni bridges us to a real
// bus): a 5-byte header — version (2), op code (0: data), an 8-bit sequence number and the frame
// count (16 bit, big-endian) — then per frame the can_id (32 bit, big-endian, CAN_EFF_FLAG
// 0x80000000 for 29-bit ids), a length byte (0x80 marks CAN FD and adds a flags byte: not used
// here) and the data bytes.
//
// UdpTransport: one UDP socket per bus on 127.0.0.1 (or any IPv4 address), non-blocking, poll()
// to the deadline; the clock is CLOCK_MONOTONIC. cannelloni itself promises neither delivery nor
// order: the sequence numbers let the receiver count gaps.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "walkex/can/transport.hpp"

namespace walkex::can {

constexpr std::uint8_t kCannelloniVersion = 2, kCannelloniData = 0;
constexpr std::size_t kCannelloniMaxFrameBytes = 4 + 1 + 8;  ///< a classic frame after the header

std::vector<std::uint8_t> encodeCannelloni(const std::vector<Frame>& frames, std::uint8_t sequence);
/// False when the datagram is not a complete version-2 data packet; `frames` then holds those
/// decoded before the error. Every frame gets `bus`.
bool decodeCannelloni(const std::uint8_t* data, std::size_t n, int bus, std::vector<Frame>& frames,
                      std::uint8_t* sequence = nullptr);

struct UdpEndpoints {
  std::string address = "127.0.0.1";
  std::array<int, 2> local_ports{20000, 20002};   ///< we receive bus b here
  std::array<int, 2> remote_ports{20001, 20003};  ///< the peer receives bus b there
};

class UdpTransport final : public Transport {
 public:
  explicit UdpTransport(const UdpEndpoints& endpoints);
  ~UdpTransport() override;
  UdpTransport(const UdpTransport&) = delete;
  UdpTransport& operator=(const UdpTransport&) = delete;

  bool send(const Frame& frame) override;  ///< one datagram per frame
  bool receive(Frame& out, double deadline) override;
  BusState state(int) const override { return BusState::kErrorActive; }
  double now() const override;
  /// Datagrams whose sequence number skipped (lost or reordered on the way), per bus.
  int sequenceGaps(int bus) const { return gaps_[bus]; }

 private:
  std::array<int, 2> fd_{-1, -1};
  std::array<std::uint8_t, 2> tx_seq_{}, rx_seq_{};
  std::array<bool, 2> rx_started_{};
  std::array<int, 2> gaps_{};
  std::array<std::vector<std::uint8_t>, 2> peer_;  // sockaddr bytes
  std::vector<Frame> decoded_, pending_;           // reused: no allocation per frame once warm
  std::size_t pending_head_ = 0;
};

}  // namespace walkex::can
