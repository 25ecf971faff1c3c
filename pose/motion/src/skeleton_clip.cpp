#include "imuposer/motion/skeleton_clip.h"

#include <Eigen/Geometry>

#include <cmath>

namespace imuposer {

int SkeletonClip::joint_index(const std::string& name) const {
  for (std::size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == name) return static_cast<int>(j);
  return -1;
}

bool SkeletonClip::frame_is_finite(int frame) const {
  for (int c = 0; c < channel_count; ++c)
    if (!std::isfinite(values[static_cast<std::size_t>(frame) * channel_count + c])) return false;
  return true;
}

Eigen::Matrix3d axis_rotation(int axis, double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

void skeleton_pose(const SkeletonClip& clip, int frame, std::vector<Eigen::Matrix3d>& rotations,
                   std::vector<Eigen::Vector3d>& positions) {
  const std::size_t n = clip.joints.size();
  rotations.resize(n);
  positions.resize(n);
  const double* v = frame >= 0 ? clip.values.data() + static_cast<std::size_t>(frame) * clip.channel_count : nullptr;
  for (std::size_t j = 0; j < n; ++j) {
    const SkeletonJoint& joint = clip.joints[j];
    Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = joint.offset;
    if (v) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
      for (const auto& [axis, index] : joint.rotation_product)
        m = m * axis_rotation(axis, v[index] * clip.radians_per_unit);
      local = joint.axis * m * joint.axis.transpose();
      for (int k = 0; k < 3; ++k)
        if (joint.translation_values[k] >= 0)
          translation[k] = (joint.translation_replaces_offset ? 0.0 : translation[k]) + v[joint.translation_values[k]];
    }
    if (joint.parent < 0) {
      rotations[j] = local;
      positions[j] = translation;
    } else {
      const auto p = static_cast<std::size_t>(joint.parent);
      rotations[j] = rotations[p] * local;
      positions[j] = positions[p] + rotations[p] * translation;
    }
  }
}

}  // namespace imuposer
