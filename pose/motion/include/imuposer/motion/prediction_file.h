// Predicted poses as files: the project's AMASS-schema motion (`predict` output), or a .npy (np.save) or
// .pt (torch.save of one tensor) a user saved from the official Python model — (N, 72) or (N, 24, 3) axis-angle, (N,
// 24, 3, 3) or (N, 216) rotation matrices (row-major, local joint rotations, SMPL joint order), at the official model's
// 25 Hz and without translation (the network predicts pose only).
#pragma once
#include <string>

#include "imuposer/core/npy.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

inline constexpr double kOfficialPredictionFps = 25.0;

// By extension: .npy and .pt as above, anything else read_amass_motion. Throws InputError naming the
// file for a shape outside those four, NaN, or a rotation matrix that is not one (|RᵀR − I| > 1e-3).
Motion read_prediction(const std::string& path);

// An array of poses in one of the four layouts above → a motion at `fps` (no translation). Throws
// InputError naming `what` as read_prediction does.
Motion motion_from_pose_array(const NpyArray& poses, double fps, const std::string& what);

}  // namespace imuposer
