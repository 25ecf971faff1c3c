#include "imuposer/gl/fxaa.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace imuposer {
namespace {

// Luma on a 0–510 scale: green-weighted colour plus alpha, so silhouette edges against a
// transparent background count as edges.
inline int luma(const std::uint8_t* p, int channels) {
  return (77 * p[0] + 179 * p[1]) / 256 + (channels == 4 ? p[3] : 255);
}

void luma_row(const std::uint8_t* row, int w, int c, int* out) {
  for (int x = 0; x < w; ++x) out[x] = luma(row + x * c, c);
}

}  // namespace

void fxaa(Image& image) {
  const int w = image.width, h = image.height, c = image.channels;
  if (w < 3 || h < 3) return;
  const std::size_t stride = static_cast<std::size_t>(w) * c;
  // Rolling copies of the unmodified rows y−1 and y (row y+1 is not yet touched), reused between
  // calls: fresh multi-megabyte buffers per frame cost more in page faults than the filter.
  thread_local std::vector<std::uint8_t> prev, cur;
  thread_local std::vector<int> lp, lc, ln;
  prev.resize(stride);
  cur.resize(stride);
  lp.resize(w);
  lc.resize(w);
  ln.resize(w);
  std::memcpy(prev.data(), image.at(0, 0), stride);
  std::memcpy(cur.data(), image.at(0, 1), stride);
  luma_row(prev.data(), w, c, lp.data());
  luma_row(cur.data(), w, c, lc.data());
  for (int y = 1; y + 1 < h; ++y) {
    const std::uint8_t* next = image.at(0, y + 1);
    luma_row(next, w, c, ln.data());
    std::uint8_t* out = image.at(0, y);
    for (int x = 1; x + 1 < w; ++x) {
      const int m = lc[x], n = lp[x], s = ln[x], e = lc[x + 1], wv = lc[x - 1];
      const int lo = std::min(std::min(std::min(m, n), std::min(s, e)), wv);
      const int hi = std::max(std::max(std::max(m, n), std::max(s, e)), wv);
      if (hi - lo < std::max(12, hi / 7)) continue;
      // A horizontal edge has its gradient along y: blend with the pixels above and below;
      // otherwise left and right. Weight by the local contrast.
      const bool horizontal = std::abs(n - s) >= std::abs(e - wv);
      const std::uint8_t* a = horizontal ? &prev[x * c] : &cur[(x - 1) * c];
      const std::uint8_t* b = horizontal ? next + x * c : &cur[(x + 1) * c];
      const std::uint8_t* mid = &cur[x * c];
      const int weight = 64 + std::min(64, 64 * (hi - lo) / std::max(hi, 1));  // of 256, for each neighbour
      for (int k = 0; k < c; ++k)
        out[x * c + k] = static_cast<std::uint8_t>((mid[k] * (256 - 2 * weight) + (a[k] + b[k]) * weight + 128) / 256);
    }
    prev.swap(cur);
    std::memcpy(cur.data(), next, stride);
    lp.swap(lc);
    lc.swap(ln);
  }
}

}  // namespace imuposer
