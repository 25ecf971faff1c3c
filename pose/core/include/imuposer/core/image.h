// An 8-bit image, rows top first, channels interleaved (3 = RGB, 4 = RGBA), sRGB-encoded.
#pragma once
#include <cstdint>
#include <vector>

namespace imuposer {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels;  // height × width × channels

  Image() = default;
  Image(int w, int h, int c);
  std::uint8_t* at(int x, int y) { return pixels.data() + (static_cast<std::size_t>(y) * width + x) * channels; }
  const std::uint8_t* at(int x, int y) const {
    return pixels.data() + (static_cast<std::size_t>(y) * width + x) * channels;
  }
  // A copy with `c` channels (dropping alpha, or adding an opaque one).
  Image with_channels(int c) const;
  // A copy scaled to w × h, each output pixel the area-weighted mean of the input pixels it covers
  // (OpenCV's INTER_AREA: no aliasing when shrinking). std::invalid_argument for a size ≤ 0.
  Image resized(int w, int h) const;
};

}  // namespace imuposer
