// What to draw: bodies (posed meshes with per-vertex colours or a material), a camera, the
// background, and the ground plane, shading and shadow switches. Nothing GL-specific.
#pragma once
#include <Eigen/Core>

#include <cmath>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/gl/camera.h"

namespace imuposer {

struct SceneBody {
  Vertices vertices;                              // #V × 3 posed, world, metres
  const Faces* faces = nullptr;                   // #F × 3; must outlive the render call
  Eigen::MatrixX3f colours;                       // #V × 3 sRGB in [0, 1]; empty = `material` everywhere
  Eigen::Vector3f material{0.80f, 0.74f, 0.66f};  // sRGB, a light-wood mannequin
};

enum class Shading {
  lit,    // three-point lighting + sky, scaling each colour's brightness only
  unlit,  // each pixel is exactly its vertex colour (error maps, the raw baseline)
};

struct Scene {
  std::vector<SceneBody> bodies;
  Camera camera;
  Eigen::Vector4f background{1.0f, 1.0f, 1.0f, 1.0f};  // sRGB + alpha; alpha 0 = transparent
  Shading shading = Shading::lit;
  bool floor = true;    // a checker ground plane under the lowest vertex
  bool shadows = true;  // a soft key-light shadow and contact darkening on the floor (floor_shadow.h)
  // The checker squares fixed to the world (a corner at x = z = 0) instead of to the bodies' centre, so that
  // bodies that travel are seen to move over the floor (world mode, issue 31).
  bool floor_world_tiles = false;
  // The floor's height (metres); NaN: under the lowest vertex. World scenes stand on y = 0 (and sink it only under
  // a body that goes lower), so a jump leaves the floor.
  double floor_y = NAN;

  // Bounds of all bodies' vertices.
  Bounds bounds() const;
};

}  // namespace imuposer
