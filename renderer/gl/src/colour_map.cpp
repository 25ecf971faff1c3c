#include "imuposer/gl/colour_map.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "imuposer/core/error.h"

namespace imuposer {
namespace {

using Stops = std::array<std::array<float, 3>, 9>;

// viridis (matplotlib, CC0) sampled at 0, 1/8, …, 1, 8-bit sRGB.
constexpr Stops kViridis = {{{68, 1, 84},
                             {71, 44, 122},
                             {59, 81, 139},
                             {44, 113, 142},
                             {33, 144, 141},
                             {39, 173, 129},
                             {92, 200, 99},
                             {170, 220, 50},
                             {253, 231, 37}}};
// Turbo (A. Mikhailov, Google, 2019, Apache-2.0) sampled at 0, 1/8, …, 1, sRGB × 1000.
constexpr Stops kTurbo = {{{190, 72, 232},
                           {269, 415, 935},
                           {148, 741, 881},
                           {250, 953, 573},
                           {589, 982, 313},
                           {932, 814, 177},
                           {1000, 502, 114},
                           {786, 175, 47},
                           {480, 16, 11}}};

Eigen::Vector3f interpolate(const Stops& s, float scale, double t) {
  const double x = t * (s.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), s.size() - 2);
  const float f = static_cast<float>(x - static_cast<double>(i));
  Eigen::Vector3f a(s[i][0], s[i][1], s[i][2]), b(s[i + 1][0], s[i + 1][1], s[i + 1][2]);
  return ((1 - f) * a + f * b) / scale;
}

}  // namespace

ColourMap parse_colour_map(const std::string& text) {
  if (text == "white-red") return ColourMap::white_red;
  if (text == "viridis") return ColourMap::viridis;
  if (text == "turbo") return ColourMap::turbo;
  throw InputError("unknown colour map '" + text + "' (expected white-red, viridis or turbo)");
}

Eigen::Vector3f map_colour(ColourMap map, double value, double lo, double hi) {
  const double t = hi > lo ? std::clamp((value - lo) / (hi - lo), 0.0, 1.0) : (value > lo ? 1.0 : 0.0);
  switch (map) {
    case ColourMap::white_red:
      return {1.0f, static_cast<float>(1 - t), static_cast<float>(1 - t)};
    case ColourMap::viridis:
      return interpolate(kViridis, 255.0f, t);
    case ColourMap::turbo:
      return interpolate(kTurbo, 1000.0f, t);
    case ColourMap::blue_red: {  // RdBu's ends (33,102,172) and (178,24,43) through white
      const Eigen::Vector3f white(1, 1, 1), blue(33 / 255.0f, 102 / 255.0f, 172 / 255.0f),
          red(178 / 255.0f, 24 / 255.0f, 43 / 255.0f);
      const float f = static_cast<float>(std::abs(2 * t - 1));
      return (1 - f) * white + f * (t < 0.5 ? blue : red);
    }
  }
  return {1, 1, 1};
}

}  // namespace imuposer
