#include "imuposer/motion/heading.h"

#include <cmath>

#include "imuposer/core/option_error.h"
#include "imuposer/core/rotation.h"

namespace imuposer {

const char* heading_mode_name(HeadingMode mode) {
  switch (mode) {
    case HeadingMode::as_recorded:
      return "as-recorded";
    case HeadingMode::calibrated:
      return "calibrated";
    case HeadingMode::random:
      return "random";
  }
  return "?";
}

HeadingMode parse_heading_mode(const std::string& text) {
  for (HeadingMode m : {HeadingMode::as_recorded, HeadingMode::calibrated, HeadingMode::random})
    if (text == heading_mode_name(m)) return m;
  throw OptionError("heading", "\x1f must be as-recorded, calibrated or random, not '" + text + "'");
}

Motion rotate_heading(const Motion& m, double radians) {
  Motion out = m;
  const Eigen::Matrix3d R = axis_angle_to_matrix(Eigen::Vector3d(0, radians, 0));
  for (Pose& p : out.frames) {
    p.rotations[0] = R * p.rotations[0];
    p.translation = R * p.translation;
  }
  return out;
}

double facing_angle(const Motion& m, int frame) {
  return facing_angle(m.frames.at(static_cast<std::size_t>(frame)).rotations[0]);
}

double facing_angle(const Eigen::Matrix3d& pelvis) {
  const Eigen::Vector3d left = pelvis.col(0);
  // forward = left × up, on the floor: (−left.z, 0, left.x).
  return std::atan2(-left.z(), left.x());
}

Motion face_forward_at_start(const Motion& m) {
  if (m.frames.empty()) return m;
  return rotate_heading(m, -facing_angle(m, 0));
}

Motion framed_as(const Motion& motion, HeadingMode mode) {
  return mode == HeadingMode::calibrated ? face_forward_at_start(motion) : motion;
}

}  // namespace imuposer
