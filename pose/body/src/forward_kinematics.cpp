#include "imuposer/body/forward_kinematics.h"

#include <stdexcept>

namespace imuposer {

Pose identity_pose(int joint_count) {
  Pose p;
  p.rotations.assign(joint_count, Eigen::Matrix3d::Identity());
  return p;
}

void forward_kinematics(const std::vector<int>& parents, const Vertices& rest_joints, const Pose& pose,
                        GlobalPose& out) {
  const std::size_t J = parents.size();
  if (pose.rotations.size() != J || static_cast<std::size_t>(rest_joints.rows()) != J)
    throw std::invalid_argument("forward_kinematics: pose has " + std::to_string(pose.rotations.size()) +
                                " rotations for " + std::to_string(J) + " joints");
  out.rotations.resize(J);
  out.joints.resize(static_cast<Eigen::Index>(J), 3);
  out.rotations[0] = pose.rotations[0];
  out.joints.row(0) = rest_joints.row(0) + pose.translation.transpose();
  for (std::size_t j = 1; j < J; ++j) {
    const int p = parents[j];
    out.rotations[j] = out.rotations[p] * pose.rotations[j];
    const Eigen::Vector3d bone = (rest_joints.row(j) - rest_joints.row(p)).transpose();
    out.joints.row(j) = out.joints.row(p) + (out.rotations[p] * bone).transpose();
  }
}

}  // namespace imuposer
