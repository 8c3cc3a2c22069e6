// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex: what `sha256sum` prints for the same
// bytes. A run records each input file's hash in run.json with it.
#pragma once

#include <string>
#include <string_view>

namespace walkex {

std::string sha256Hex(std::string_view bytes);

}  // namespace walkex
