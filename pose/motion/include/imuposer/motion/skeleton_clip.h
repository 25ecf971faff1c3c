// A motion on its source skeleton, as BVH and ASF/AMC files hold it: a joint tree with offsets, and
// per frame the raw channel values. Frames are kept as values (F × channels doubles) rather than
// transforms, so a long clip costs a few bytes per channel; `skeleton_pose` evaluates one frame.
#pragma once
#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace imuposer {

struct SkeletonJoint {
  std::string name;
  int parent = -1;  // index of the parent joint, < this joint's index; −1 for the root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // position in the parent's frame at the zero pose, file units
  // Local rotation = axis · (Π rotation_product) · axisᵀ: `axis` is ASF's bone `axis` (identity for BVH);
  // the product runs left to right over (axis 0/1/2 = X/Y/Z, index into a frame's values).
  Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();
  std::vector<std::pair<int, int>> rotation_product;
  // Index into a frame's values of the X/Y/Z translation channels, −1 if absent. The local translation
  // is offset + those values, or, when `translation_replaces_offset`, those values on the axes that have
  // a channel (the offset on the others): BVH writers disagree on non-root joints (bvh_reader.h).
  std::array<int, 3> translation_values{-1, -1, -1};
  bool translation_replaces_offset = false;
};

struct SkeletonClip {
  std::string source;                 // file it came from, for messages
  std::vector<SkeletonJoint> joints;  // parents before children
  int channel_count = 0;              // values per frame
  double fps = 0;
  double metres_per_unit = 0;   // 0: unknown (BVH), to be detected from the skeleton's size
  double radians_per_unit = 1;  // angle channels' unit (degrees → π/180)
  std::vector<double> values;   // frame-major, frame_count() × channel_count; may hold NaN (a bad frame)

  int frame_count() const { return channel_count > 0 ? static_cast<int>(values.size() / channel_count) : frame_rows; }
  int frame_rows = 0;                              // frame count when there are no channels at all
  int joint_index(const std::string& name) const;  // −1 if absent
  bool frame_is_finite(int frame) const;
};

// Global joint rotations (joint frame → file world) and positions (file units) of `frame`, or of the
// zero pose (every channel 0) when frame = −1.
void skeleton_pose(const SkeletonClip& clip, int frame, std::vector<Eigen::Matrix3d>& rotations,
                   std::vector<Eigen::Vector3d>& positions);

// Rotation about X/Y/Z (axis 0/1/2) by `radians`.
Eigen::Matrix3d axis_rotation(int axis, double radians);

}  // namespace imuposer
