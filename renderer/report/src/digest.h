// A report item's input stamp (core/digest.h) over its motion, so that a rerun redoes exactly the
// items whose inputs changed.
#pragma once
#include "imuposer/core/digest.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

inline void digest_motion(Digest& d, const Motion& m) {
  d.number(m.fps);
  for (const Pose& p : m.frames) {
    for (const Eigen::Matrix3d& r : p.rotations) d.bytes(r.data(), sizeof(double) * 9);
    d.bytes(p.translation.data(), sizeof(double) * 3);
  }
}

}  // namespace imuposer
