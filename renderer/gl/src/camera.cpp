#include "imuposer/gl/camera.h"

#include <Eigen/Geometry>

#include <cmath>

#include "imuposer/core/error.h"

namespace imuposer {

View parse_view(const std::string& text) {
  if (text == "front") return View::front;
  if (text == "side") return View::side;
  if (text == "top") return View::top;
  throw InputError("unknown view '" + text + "' (expected front, side or top)");
}

Camera frame_view(View view, const Bounds& b, double aspect) {
  Camera c;
  const Eigen::Vector3d size = b.hi - b.lo;
  Eigen::Vector3d dir(0, 0, 1), up(0, 1, 0);
  double width = size.x(), height = size.y(), depth = size.z();  // across the image, up it, along the view
  switch (view) {
    case View::front:
      break;
    case View::side:
      dir = {1, 0, 0};
      width = size.z();
      height = size.y();
      depth = size.x();
      break;
    case View::top:
      dir = {0, 1, 0};
      up = {0, 0, -1};
      width = size.x();
      height = size.z();
      depth = size.y();
      break;
  }
  const double margin = 1.12;
  const double half_v = std::tan(c.fov_y_deg * M_PI / 360.0);
  const double need = std::max(height, width / aspect) * margin;
  const double dist = need / (2 * half_v) + depth / 2;
  c.target = b.centre();
  c.eye = c.target + dist * dir;
  if (view != View::top) c.eye.y() += 0.15 * height;  // look slightly down, as a person would
  c.up = up;
  return c;
}

Camera CameraRig::at(double t, const Eigen::Vector3d& root, const Eigen::Vector3d& first_root, const Bounds& bounds,
                     double aspect) const {
  Camera c = frame_view(view, bounds, aspect);
  if (mode == Mode::fixed) return c;
  const Eigen::Vector3d shift = root - first_root;
  c.eye += shift;
  c.target += shift;
  if (mode == Mode::orbit) {
    const Eigen::AngleAxisd turn(orbit_deg_per_s * t * M_PI / 180.0, Eigen::Vector3d::UnitY());
    c.eye = c.target + turn * (c.eye - c.target);
  }
  return c;
}

Eigen::Matrix4f view_matrix(const Camera& c) {
  const Eigen::Vector3d f = (c.target - c.eye).normalized();
  const Eigen::Vector3d s = f.cross(c.up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(c.eye);
  m(1, 3) = -u.dot(c.eye);
  m(2, 3) = f.dot(c.eye);
  return m.cast<float>();
}

Eigen::Matrix4f perspective_matrix(const Camera& c, double aspect, double n, double f) {
  const double t = 1.0 / std::tan(c.fov_y_deg * M_PI / 360.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2 * f * n / (n - f);
  m(3, 2) = -1;
  return m.cast<float>();
}

}  // namespace imuposer
