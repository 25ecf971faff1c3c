// Pose-estimation metrics as the TransPose/IMUPoser evaluators compute them.
//
// Before scoring, joints 0, 7, 8, 10, 11, 20, 21, 22, 23 (root, ankles, feet, wrists, hands) are set to
// the identity in both motions (the official protocol: IMUs cannot observe them). Then, per frame:
//   MPJRE  mean over the 24 joints of the angle between predicted and true global rotations, degrees
//   MPJPE  mean joint-position distance, root at the origin (no translation), cm
//   MPJVE  mean mesh-vertex distance, same alignment, cm
//   jitter mean norm of the predicted joints' third difference × fps³, in 10² m/s³ (truth_jitter: the
//          same of the true joints — the motion's own, what a prediction that follows it exactly has)
// and per body region (vertices and joints by their dominant joint: arms, legs, torso, head; and by side:
// left_arm, right_arm, left_leg, right_leg) and for end effectors (joints 7, 8, 20, 21: the official set;
// vertices of those joints) vs the other joints.
// Device bones: for each IMU location (lw rw lp rp h), the mean angle (degrees) between the predicted and
// true global rotations of the joint whose orientation its device measures (18, 19, 1, 2, 15: forearms,
// thighs, head), on the unaltered poses (root rotation kept): what a device present should pin down.
// Pelvis: the angle between predicted and true global pelvis rotations, and its heading part alone
// (|difference of facing_angle|, heading.h): a wrong facing direction inflates every global metric.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/motion/motion.h"
#include "imuposer/scoring/root_metrics.h"

namespace imuposer {

struct PoseErrors {
  double mpjre_deg = 0, mpjpe_cm = 0, mpjve_cm = 0, jitter = 0, truth_jitter = 0;
  std::map<std::string, double> region_mpjpe_cm,
      region_mpjve_cm;  // "arms" "legs" "torso" "head" "end_effectors" "other_joints" + the four sided limbs
  std::map<std::string, double> bone_rotation_deg;  // per location name: its device bone's global rotation error
  double pelvis_rotation_deg = 0, pelvis_yaw_deg = 0;
  long frames = 0;
  double mpjve_cm_sd = 0;  // mean_errors: frame-weighted standard deviation of the parts' MPJVE (0 for one part)
  std::vector<double> frame_mpjpe_cm, frame_mpjve_cm;  // per frame (pose_errors only; mean_errors leaves them empty)
  // Root motion (root_metrics.h): filled by eval for models with a root-motion network; clips = 0 otherwise.
  RootErrors root;
};

// Throws InputError when the two motions differ in frame count.
PoseErrors pose_errors(const BodyModel& body, const Motion& predicted, const Motion& truth);

// Frame-weighted mean of several results.
PoseErrors mean_errors(const std::vector<PoseErrors>& parts);

// The joints the official protocol sets to identity before scoring.
extern const std::array<int, 9> kIgnoredJoints;

}  // namespace imuposer
