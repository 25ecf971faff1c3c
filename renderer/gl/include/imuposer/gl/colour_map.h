// Colour maps for per-vertex error: the paper's white→red, viridis and turbo. Colours are sRGB in
// [0, 1]; values outside [lo, hi] clamp to the ends.
#pragma once
#include <Eigen/Core>

#include <string>

namespace imuposer {

// white_red, viridis, turbo: sequential (errors, 0 … max); blue_red: diverging (a difference of errors,
// −max … +max: blue below the middle, white at it, red above; ColorBrewer's RdBu ends).
enum class ColourMap { white_red, viridis, turbo, blue_red };

// "white-red" | "viridis" | "turbo"; throws InputError naming `text` otherwise.
ColourMap parse_colour_map(const std::string& text);

// The colour of `value` on `map` over [lo, hi] (the paper: white→red over 0–1 m).
Eigen::Vector3f map_colour(ColourMap map, double value, double lo = 0.0, double hi = 1.0);

}  // namespace imuposer
