// One frame of an AMASS-layout motion file (see motion.h), as the snapshot command needs it.
#pragma once
#include <string>

#include "imuposer/body/pose.h"

namespace imuposer {

// Throws InputError naming the file and key for a missing key, wrong shape, NaN, or `frame` out of range.
Pose read_amass_frame(const std::string& path, long frame);

}  // namespace imuposer
