// A soft shadow and contact darkening on the ground plane, computed on the CPU from the posed
// vertices (no second geometry pass, which on llvmpipe costs as much as the scene itself).
#pragma once
#include <Eigen/Core>

#include <vector>

#include "imuposer/gl/scene.h"

namespace imuposer {

struct FloorShadow {
  int size = 0;                    // texels per side
  Eigen::Vector2f origin;          // world (x, z) of texel (0, 0)'s corner
  float extent = 0;                // world metres covered per side
  std::vector<std::uint8_t> mask;  // size × size darkness, 0 (lit) – 255 (fully shadowed), row = z

  // Vertices projected along `to_light` (unit, pointing toward the light) onto the plane y = floor_y
  // mark the shadow; vertices within 0.25 m of the floor add contact darkening straight below; both
  // blurred (a separable box blur of radius 2 texels) so edges are soft.
  static FloorShadow compute(const Scene& scene, const Eigen::Vector3f& to_light, float floor_y,
                             const Eigen::Vector2f& centre, float extent, int size = 128);
};

}  // namespace imuposer
