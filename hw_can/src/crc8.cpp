#include "walkex/can/crc8.hpp"

#include <array>

namespace walkex::can {
namespace {

constexpr std::array<std::uint8_t, 256> table() {
  std::array<std::uint8_t, 256> t{};
  for (int i = 0; i < 256; ++i) {
    std::uint8_t c = static_cast<std::uint8_t>(i);
    for (int b = 0; b < 8; ++b)
      c = static_cast<std::uint8_t>((c & 0x80) ? (c << 1) ^ 0x1D : (c << 1));
    t[i] = c;
  }
  return t;
}
constexpr auto kTable = table();

}  // namespace

std::uint8_t crc8(const std::uint8_t* data, std::size_t n, std::uint8_t init) {
  std::uint8_t c = init;
  for (std::size_t i = 0; i < n; ++i) c = kTable[c ^ data[i]];
  return static_cast<std::uint8_t>(c ^ 0xFF);
}

}  // namespace walkex::can
