// Joint-rotation refinement (the paper's, after AvatarPoser): for each location that carries a device,
// the local rotations of the chain above its bone are adjusted so that the bone's global orientation
// matches the IMU's — wrist (site joint 18/19): shoulder and elbow; head (15): neck and head; pocket
// (1/2): the hip — by a few Adam iterations per frame on small axis-angle corrections, with a prior
// that keeps them near the network's prediction (central-difference gradients; 10 steps cost
// 60–120 loss evaluations per device and frame).
#pragma once
#include <vector>

#include "imuposer/body/pose.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"

namespace imuposer {

struct RefineOptions {
  int iterations = 10;         // Adam steps per frame and location
  double learning_rate = 0.1;  // radians per step, Adam's scale
  double prior_weight = 0.1;   // weight of |correction|² against the orientation mismatch
};

// `poses` (24 SMPL local rotations each) and `imu` frame by frame (same count: InputError otherwise).
void refine_poses(std::vector<Pose>& poses, const ImuSequence& imu, LocationSet present,
                  const RefineOptions& options = {});

}  // namespace imuposer
