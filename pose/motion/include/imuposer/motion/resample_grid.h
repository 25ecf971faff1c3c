// The one time grid every resampler in the pose library uses (internal), so that resampled motions
// (pose targets) and synthesized IMUs at the same rate line up frame for frame.
#pragma once
#include <algorithm>
#include <cmath>
#include <utility>

namespace imuposer {

// Output samples covering the span of `n` input samples: floor((n − 1) / in · out) + 1.
inline long resampled_count(long n, double in_fps, double out_fps) {
  return static_cast<long>(std::floor((static_cast<double>(n) - 1) / in_fps * out_fps + 1e-9)) + 1;
}

// Output sample i sits at input position i · in / out = k + u (k clamped to the last input sample).
inline std::pair<long, double> source_position(long i, double in_fps, double out_fps, long n) {
  const double t = static_cast<double>(i) * in_fps / out_fps;
  const long k = std::min<long>(static_cast<long>(std::floor(t)), n - 1);
  return {k, t - static_cast<double>(k)};
}

}  // namespace imuposer
