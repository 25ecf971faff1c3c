#include "imuposer/motion/amass_frame.h"

#include "imuposer/core/error.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

Pose read_amass_frame(const std::string& path, long frame) {
  Motion m = read_amass_motion(path);
  if (frame < 0 || frame >= m.frame_count())
    throw InputError(path + ": frame " + std::to_string(frame) + " out of range (the motion has " +
                     std::to_string(m.frame_count()) + " frames)");
  return std::move(m.frames[frame]);
}

}  // namespace imuposer
