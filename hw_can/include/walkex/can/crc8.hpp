// CRC-8 of the command frames: SAE J1850 (polynomial 0x1D, initial value 0xFF, final XOR 0xFF),
// the CRC AUTOSAR's E2E profile 1 protects CAN signals with. Check value ("123456789") 0x4B.
#pragma once

#include <cstddef>
#include <cstdint>

namespace walkex::can {

std::uint8_t crc8(const std::uint8_t* data, std::size_t n, std::uint8_t init = 0xFF);

}  // namespace walkex::can
