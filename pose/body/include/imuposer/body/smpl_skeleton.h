// SMPL's 24-joint kinematic tree, joint names and the paper's IMU sites.
#pragma once
#include <array>
#include <string>
#include <string_view>

namespace imuposer {

constexpr int kSmplJointCount = 24;

// SMPL's joints by name, in SMPL order (the value is the joint index): `smpl::left_knee` = 4.
namespace smpl {
enum Joint : int {
  pelvis,
  left_hip,
  right_hip,
  spine1,
  left_knee,
  right_knee,
  spine2,
  left_ankle,
  right_ankle,
  spine3,
  left_foot,
  right_foot,
  neck,
  left_collar,
  right_collar,
  head,
  left_shoulder,
  right_shoulder,
  left_elbow,
  right_elbow,
  left_wrist,
  right_wrist,
  left_hand,
  right_hand
};
static_assert(right_hand + 1 == 24);
}  // namespace smpl

// Parent of each joint (−1 for the pelvis), SMPL order.
extern const std::array<int, kSmplJointCount> kSmplParents;
// SMPL joint names as in the SMPL/SMPL-X code ("pelvis", "left_hip", ..., "right_hand").
extern const std::array<std::string_view, kSmplJointCount> kSmplJointNames;

// Named IMU sites: the five device locations of the paper plus the pelvis.
constexpr int kSiteCount = 6;
extern const std::array<std::string_view, kSiteCount> kSiteNames;  // lw rw lp rp h pelvis
// Vertex of each site on the official SMPL mesh (6,890 vertices) and the joint whose global
// rotation gives the site's orientation.
extern const std::array<int, kSiteCount> kSmplSiteVertices;       // 1961 5424 876 4362 411 3021
extern const std::array<int, kSiteCount> kSiteOrientationJoints;  // 18 19 1 2 15 0

// The SMPL-H (52-joint) joint that fills SMPL slot `j`, as the official IMUPoser/AMASS code maps it:
// joints 0–21 are shared; slots 22 and 23 (hands) take SMPL-H 22 and 37 (the index-finger bases).
int smplh_joint_of_smpl_slot(int j);

// Index of the SMPL joint called `name`, or −1.
int smpl_joint_index(std::string_view name);

}  // namespace imuposer
