#include "imuposer/body/smpl_skeleton.h"

namespace imuposer {

const std::array<int, kSmplJointCount> kSmplParents = {-1, 0, 0, 0,  1,  2,  3,  4,  5,  6,  7,  8,
                                                       9,  9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};

const std::array<std::string_view, kSmplJointCount> kSmplJointNames = {
    "pelvis",     "left_hip",    "right_hip",    "spine1",      "left_knee",     "right_knee",
    "spine2",     "left_ankle",  "right_ankle",  "spine3",      "left_foot",     "right_foot",
    "neck",       "left_collar", "right_collar", "head",        "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow", "left_wrist",   "right_wrist", "left_hand",     "right_hand"};

const std::array<std::string_view, kSiteCount> kSiteNames = {"lw", "rw", "lp", "rp", "h", "pelvis"};
const std::array<int, kSiteCount> kSmplSiteVertices = {1961, 5424, 876, 4362, 411, 3021};
const std::array<int, kSiteCount> kSiteOrientationJoints = {18, 19, 1, 2, 15, 0};

int smplh_joint_of_smpl_slot(int j) {
  return j < 22 ? j : (j == 22 ? 22 : 37);
}

int smpl_joint_index(std::string_view name) {
  for (int j = 0; j < kSmplJointCount; ++j)
    if (kSmplJointNames[j] == name) return j;
  return -1;
}

}  // namespace imuposer
