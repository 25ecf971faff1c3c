#include "imuposer/gl/floor_shadow.h"

#include <algorithm>
#include <cmath>

namespace imuposer {
namespace {

// A separable box blur of radius r (along x, then along z), in place.
void box_blur(std::vector<float>& v, int n, int r) {
  std::vector<float> tmp(v.size());
  for (int pass = 0; pass < 2; ++pass) {
    for (int z = 0; z < n; ++z)
      for (int x = 0; x < n; ++x) {
        float s = 0;
        int count = 0;
        for (int k = -r; k <= r; ++k) {
          const int xx = pass == 0 ? x + k : x, zz = pass == 0 ? z : z + k;
          if (xx < 0 || xx >= n || zz < 0 || zz >= n) continue;
          s += v[static_cast<std::size_t>(zz) * n + xx];
          ++count;
        }
        tmp[static_cast<std::size_t>(z) * n + x] = s / static_cast<float>(count);
      }
    v.swap(tmp);
  }
}

}  // namespace

FloorShadow FloorShadow::compute(const Scene& scene, const Eigen::Vector3f& to_light, float floor_y,
                                 const Eigen::Vector2f& centre, float extent, int size) {
  FloorShadow s;
  s.size = size;
  s.extent = extent;
  s.origin = centre - Eigen::Vector2f::Constant(0.5f * extent);
  std::vector<float> shadow(static_cast<std::size_t>(size) * size, 0.0f), contact(shadow.size(), 0.0f);
  const float scale = static_cast<float>(size) / extent;
  auto cell = [&](float x, float z, int& i) {
    const int cx = static_cast<int>(std::floor((x - s.origin.x()) * scale)),
              cz = static_cast<int>(std::floor((z - s.origin.y()) * scale));
    if (cx < 0 || cx >= size || cz < 0 || cz >= size) return false;
    i = cz * size + cx;
    return true;
  };
  const float ly = std::max(to_light.y(), 0.05f);
  for (const SceneBody& b : scene.bodies)
    for (Eigen::Index v = 0; v < b.vertices.rows(); ++v) {
      const float x = static_cast<float>(b.vertices(v, 0)), y = static_cast<float>(b.vertices(v, 1)),
                  z = static_cast<float>(b.vertices(v, 2));
      const float h = y - floor_y;
      int i;
      if (cell(x - h / ly * to_light.x(), z - h / ly * to_light.z(), i)) shadow[i] = 1.0f;
      if (h < 0.25f && cell(x, z, i)) contact[i] = std::max(contact[i], 1.0f - h / 0.25f);
    }
  box_blur(shadow, size, 2);
  box_blur(contact, size, 2);
  s.mask.resize(shadow.size());
  for (std::size_t i = 0; i < shadow.size(); ++i)
    s.mask[i] = static_cast<std::uint8_t>(
        std::lround(255.0f * std::min(1.0f, 0.55f * std::min(1.0f, 1.6f * shadow[i]) + 0.6f * contact[i])));
  return s;
}

}  // namespace imuposer
