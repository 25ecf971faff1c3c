// Predicted poses as files: the project's AMASS-schema motion (`predict` output), or a .npy a user saved
// from the official Python model — (N, 72) or (N, 24, 3) axis-angle, (N, 24, 3, 3) or (N, 216)
// rotation matrices (row-major, local joint rotations, SMPL joint order), at the official model's
// 25 Hz and without translation (the network predicts pose only).
#pragma once
#include <string>

#include "imuposer/motion/motion.h"

namespace imuposer {

inline constexpr double kOfficialPredictionFps = 25.0;

// By extension: .npy as above, anything else read_amass_motion. Throws InputError naming the file
// for a shape outside those four, NaN, or a rotation matrix that is not one (|RᵀR − I| > 1e-3).
Motion read_prediction(const std::string& path);

}  // namespace imuposer
