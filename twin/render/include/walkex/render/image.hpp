// An 8-bit RGB image, row 0 at the top, and its PNG file.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace walkex::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width · height · 3, row-major from the top

  std::array<std::uint8_t, 3> at(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// Writes `image` as an 8-bit RGB PNG at `path` (through a temporary name, then renamed: a
/// reader never sees half a file); std::runtime_error naming the path on failure.
void writePng(const Image& image, const std::string& path);

}  // namespace walkex::render
