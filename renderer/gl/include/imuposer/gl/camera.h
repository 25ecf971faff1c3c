// Cameras: named views that frame the bodies, explicit cameras, and rigs for sequences (fixed,
// following the root, orbiting). World frame: metres, Y up, bodies face +Z.
#pragma once
#include <Eigen/Core>

#include <string>

namespace imuposer {

struct Camera {
  Eigen::Vector3d eye{0, 1, 4}, target{0, 1, 0}, up{0, 1, 0};
  double fov_y_deg = 30;  // vertical field of view
};

struct Bounds {
  Eigen::Vector3d lo, hi;
  Eigen::Vector3d centre() const { return 0.5 * (lo + hi); }
};

// front: from +Z (facing the body); side: from +X (the body's left); top: from above, the body's
// front toward the image bottom.
enum class View { front, side, top };
View parse_view(const std::string& text);  // throws InputError naming `text`

// A camera on `view`'s axis that fits `bounds` into an image of width/height `aspect` with a margin.
Camera frame_view(View view, const Bounds& bounds, double aspect);

// For sequences: fixed (framed on the first frame's bounds), follow (moves with the root), or
// orbit (turns about the root at `orbit_deg_per_s`).
struct CameraRig {
  enum class Mode { fixed, follow, orbit } mode = Mode::fixed;
  View view = View::front;
  double orbit_deg_per_s = 30;
  // The camera at time `t` seconds, for a root at `root` and the first frame's `bounds`.
  Camera at(double t, const Eigen::Vector3d& root, const Eigen::Vector3d& first_root, const Bounds& bounds,
            double aspect) const;
};

Eigen::Matrix4f view_matrix(const Camera& c);
Eigen::Matrix4f perspective_matrix(const Camera& c, double aspect, double near_m, double far_m);

}  // namespace imuposer
