#include "imuposer/core/image.h"

#include <opencv2/imgproc.hpp>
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

Image Image::resized(int w, int h) const {
  Image out(w, h, channels);
  const int type = channels == 4 ? CV_8UC4 : CV_8UC3;
  const cv::Mat in(height, width, type, const_cast<std::uint8_t*>(pixels.data()));
  cv::Mat dst(h, w, type, out.pixels.data());
  cv::resize(in, dst, dst.size(), 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace imuposer
