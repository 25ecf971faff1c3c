#include "imuposer/core/image.h"

#include <stdexcept>

namespace imuposer {

Image::Image(int w, int h, int c) : width(w), height(h), channels(c), pixels(static_cast<std::size_t>(w) * h * c, 0) {
  if (w <= 0 || h <= 0 || (c != 3 && c != 4)) throw std::invalid_argument("Image: bad size or channel count");
}

Image Image::with_channels(int c) const {
  if (c == channels) return *this;
  Image out(width, height, c);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* s = at(x, y);
      std::uint8_t* d = out.at(x, y);
      d[0] = s[0];
      d[1] = s[1];
      d[2] = s[2];
      if (c == 4) d[3] = channels == 4 ? s[3] : 255;
    }
  return out;
}

}  // namespace imuposer
