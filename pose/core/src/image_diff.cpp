#include "imuposer/core/image_diff.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace imuposer {
namespace {

int channel(const Image& im, int x, int y, int c) {
  return c < im.channels ? im.at(x, y)[c] : 255;
}

int pixel_difference(const Image& a, const Image& b, int x, int y) {
  int d = 0;
  for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(channel(a, x, y, c) - channel(b, x, y, c)));
  return d;
}

void check_sizes(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("images differ in size: " + std::to_string(a.width) + "×" + std::to_string(a.height) +
                                " and " + std::to_string(b.width) + "×" + std::to_string(b.height));
}

}  // namespace

ImageDiff compare_images(const Image& a, const Image& b, int threshold) {
  check_sizes(a, b);
  ImageDiff d;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const int p = pixel_difference(a, b, x, y);
      d.largest = std::max(d.largest, p);
      d.differing += p > threshold;
    }
  d.fraction = static_cast<double>(d.differing) / (static_cast<double>(a.width) * a.height);
  return d;
}

Image difference_image(const Image& a, const Image& b, int threshold) {
  check_sizes(a, b);
  Image out(a.width, a.height, 3);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const int p = pixel_difference(a, b, x, y);
      std::uint8_t* o = out.at(x, y);
      if (p > threshold) {
        o[0] = static_cast<std::uint8_t>(std::min(255, 128 + p));
        o[1] = o[2] = 0;
      } else {
        const int grey = (channel(a, x, y, 0) + channel(a, x, y, 1) + channel(a, x, y, 2)) / 9 + 40;
        o[0] = o[1] = o[2] = static_cast<std::uint8_t>(grey);
      }
    }
  return out;
}

}  // namespace imuposer
