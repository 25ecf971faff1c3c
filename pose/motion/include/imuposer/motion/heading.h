// The heading of a motion: its turn about the vertical (world +Y, SMPL's up).
//
// A calibrated recording faces +Z at its start, as the live system and the real datasets have it (the
// user stands facing forward while the devices are calibrated). The facing direction of a frame is
// taken from the pelvis's left axis (its global +X) projected on the floor and turned a quarter turn —
// unlike its forward axis it stays horizontal when the body bends forward.
#pragma once
#include "imuposer/motion/motion.h"

namespace imuposer {

// How sequences are turned before IMUs are synthesized from them (training, eval, report, predict).
enum class HeadingMode {
  as_recorded,  // untouched
  calibrated,   // turned to face +Z at frame 0 (training adds a bounded random error, SynthOptions)
  random,       // turned by a uniform random angle (training only)
};
// "as-recorded" | "calibrated" | "random"; parse_heading_mode throws OptionError("heading") otherwise.
const char* heading_mode_name(HeadingMode mode);
HeadingMode parse_heading_mode(const std::string& text);

// Turns a motion about the vertical axis through the origin by `radians` (rotations and translation).
Motion rotate_heading(const Motion& motion, double radians);
// The facing angle (radians, atan2(forward.x, forward.z): 0 = facing +Z) of frame `frame`'s pelvis.
double facing_angle(const Motion& motion, int frame = 0);
// The same of a pelvis's global rotation.
double facing_angle(const Eigen::Matrix3d& pelvis);
// The motion turned so that frame 0 faces +Z (an empty motion is returned as it is).
Motion face_forward_at_start(const Motion& motion);
// A recorded motion framed as `mode` says: calibrated = face_forward_at_start, else as it is (random is a
// training-time draw, not a framing: as it is).
Motion framed_as(const Motion& motion, HeadingMode mode);

}  // namespace imuposer
