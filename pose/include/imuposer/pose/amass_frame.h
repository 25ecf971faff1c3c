// One frame of an AMASS-layout motion file (`poses` (N, 72) SMPL or (N, 156) SMPL-H axis-angle,
// optional `trans` (N, 3)), as the snapshot command needs it. SMPL-H poses keep joints 0–21 and take
// hand joints 22 and 37 for slots 22 and 23, as the official IMUPoser/AMASS code does.
#pragma once
#include <string>

#include "imuposer/pose/pose.h"

namespace imuposer {

// Throws InputError naming the file and key for a missing key, wrong shape, NaN, or `frame` out of range.
Pose read_amass_frame(const std::string& path, long frame);

// Number of frames in the file's `poses`.
long amass_frame_count(const std::string& path);

}  // namespace imuposer
