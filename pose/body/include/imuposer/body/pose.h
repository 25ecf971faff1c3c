// One frame of body pose: local joint rotations (each relative to its parent's frame) and the root
// translation (metres, world frame). Joint order is the body's (SMPL's for 24-joint bodies).
#pragma once
#include <Eigen/Core>

#include <vector>

namespace imuposer {

struct Pose {
  std::vector<Eigen::Matrix3d> rotations;                 // #J local rotations
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // added to every posed vertex and joint
};

// All-identity pose with zero translation.
Pose identity_pose(int joint_count);

}  // namespace imuposer
