// libFuzzer target for everything that parses bytes from a bus: a CAN frame through the
// message set's decoders (command and feedback), the CRC and alive-counter checks, a cannelloni
// datagram and a candump line. Built with clang (tests/fuzz/run_fuzz.sh); in CI it runs 60 s.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "walkex/can/candump_log.hpp"
#include "walkex/can/cannelloni.hpp"
#include "walkex/can/codec.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/model/load.hpp"

namespace {
const walkex::model::Model& heap() {
  static const walkex::model::Model m = walkex::model::loadModel(
      walkex::model::defaultUrdfPath(), walkex::model::defaultMachinePath());
  return m;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace walkex;
  static const can::MessageSet set(heap());
  static interface::Command cmd(heap());
  static interface::Measurement meas(heap());
  static can::AliveCounterCheck counter;
  if (size >= 3) {  // a frame: id from the first two bytes, length from the third
    can::Frame f;
    f.id = (static_cast<std::uint32_t>(data[0]) << 8 | data[1]) & 0x7FF;
    f.length = static_cast<std::uint8_t>(data[2] % 9);
    std::memcpy(f.data.data(), data + 3, std::min<std::size_t>(size - 3, 8));
    can::decodeCommand(set, f, cmd);
    can::decodeFeedback(set, f, meas);
    counter.accept(can::aliveCounter(f));
    (void)can::crcValid(f);
  }
  std::vector<can::Frame> frames;
  can::decodeCannelloni(data, size, 0, frames);
  can::Frame parsed;
  can::parseCandumpLine(std::string(reinterpret_cast<const char*>(data), size), parsed);
  return 0;
}
