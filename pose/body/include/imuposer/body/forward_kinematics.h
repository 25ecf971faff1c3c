// Forward kinematics over a kinematic tree (SMPL's convention).
#pragma once
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/body/pose.h"

namespace imuposer {

// Global joint transforms of one frame.
struct GlobalPose {
  std::vector<Eigen::Matrix3d> rotations;  // #J global rotations (joint frame → world)
  Vertices joints;                         // #J × 3 posed joint positions, metres, world (translation included)
};

// parents     #J, parents[0] = −1, parents[j] < j
// rest_joints #J × 3 rest-pose joint positions
// pose        #J local rotations + root translation
// out         global rotations G_j = G_parent(j) · R_j and positions
//             p_j = p_parent(j) + G_parent(j) (J_j − J_parent(j)); p_0 = J_0 + translation.
void forward_kinematics(const std::vector<int>& parents, const Vertices& rest_joints, const Pose& pose,
                        GlobalPose& out);

}  // namespace imuposer
