// The mean-pose baseline (issue 29), scored by evaluate_constant_pose (prediction_folder.h).
#pragma once
#include <string>
#include <vector>

#include "imuposer/body/pose.h"
#include "imuposer/motion/heading.h"

namespace imuposer {

// The mean-pose baseline: the training motions' mean local joint rotations as one constant prediction of
// every frame and combination — the yardstick every comparison table carries (a method that does not beat
// it has learnt nothing from its IMUs). Per joint, the chordal L2 mean: the arithmetic mean of its rotation
// matrices over every frame of every motion (each framed as `heading`, resampled to 25 Hz so that every
// second counts the same), projected onto SO(3) by SVD (the rotation nearest it in the Frobenius norm). The
// root's entry is its global orientation: with `calibrated` framing, upright, facing near +Z.
Pose mean_pose(const std::vector<std::string>& motion_files, HeadingMode heading = HeadingMode::calibrated);

}  // namespace imuposer
