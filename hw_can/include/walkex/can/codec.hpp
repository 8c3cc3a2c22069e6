// Packing values into the message set's frames and back: fixed point with saturation, and the
// command frames' protection (alive counter, CRC-8 over the id and the payload).
#pragma once

#include <cstdint>
#include <vector>

#include "walkex/can/frame.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/interface/robot_interface.hpp"

namespace walkex::can {

/// raw = round((value − offset) / scale), saturated to the signal's signed width; NaN → 0.
void writeSignal(Frame& f, const Signal& s, double value);
double readSignal(const Frame& f, const Signal& s);

/// Puts the alive counter (low nibble of byte 6) and the CRC-8 (byte 7) on a protected frame.
void seal(Frame& f, std::uint8_t counter);
/// True when byte 7 is the CRC-8 of the id and bytes 0–6.
bool crcValid(const Frame& f);
std::uint8_t aliveCounter(const Frame& f);

/// Tracks a protected message's alive counter: a frame is fresh when its counter advanced by
/// 1–3 (up to two frames lost); a repeat or an older counter (a duplicate, a stale frame
/// replayed after an outage) is rejected. The first frame after reset() is taken as is.
class AliveCounterCheck {
 public:
  bool accept(std::uint8_t counter);
  void reset() { synced_ = false; }

 private:
  bool synced_ = false;
  std::uint8_t last_ = 0;
};

/// Controller side: Command → the command frames (one per command message), sealed with
/// `counter`. `out` is resized once to the number of command messages.
void encodeCommand(const MessageSet& set, const interface::Command& cmd, std::uint8_t counter,
                   double stamp, std::vector<Frame>& out);
/// Machine side: a command frame's values into `cmd` (joints of that frame only). False, and
/// nothing written, when the id is no command, the CRC is wrong or the length is short.
bool decodeCommand(const MessageSet& set, const Frame& f, interface::Command& cmd);

/// Machine side: the joint feedback, efforts and IMUs of a Measurement as frames (GNSS too when
/// `with_gnss`); wheels have no encoder and are not sent.
void encodeFeedback(const MessageSet& set, const interface::Measurement& m, bool with_gnss,
                    double stamp, std::vector<Frame>& out);
/// Controller side: one feedback frame into `m`. Returns the message it was, or nullptr.
const Message* decodeFeedback(const MessageSet& set, const Frame& f, interface::Measurement& m);

}  // namespace walkex::can
