// Tests: joint-rotation refinement.
#include "imuposer/scoring/refinement.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "imuposer/body/forward_kinematics.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/rotation.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/scoring/metrics.h"
#include "imuposer/scoring/model_input.h"
#include "test_support.h"

namespace imuposer {
namespace {

using test::error_of;

TEST(Refinement, TurnsTheChainTowardsTheImuOrientation) {
  const Motion truth = test::walking_motion(30, 25, 0.0);
  const ImuSequence imu = synthesize_imus(test::default_body(), truth, kModelFps);
  const Motion truth25 = resample(truth, kModelFps);
  // A prediction with the left elbow and the neck 25° off.
  std::vector<Pose> pred = truth25.frames;
  for (Pose& p : pred) {
    p.rotations[18] = p.rotations[18] * axis_angle_to_matrix(Eigen::Vector3d(0.44, 0, 0));
    p.rotations[12] = p.rotations[12] * axis_angle_to_matrix(Eigen::Vector3d(0, 0, 0.44));
  }
  auto site_error = [&](const std::vector<Pose>& poses, int frame, int location) {
    GlobalPose g;
    forward_kinematics(test::default_body().parents, test::default_body().rest_joints(), poses[frame], g);
    return Eigen::AngleAxisd(g.rotations[kSiteOrientationJoints[location]].transpose() *
                             imu.orientation[frame][location])
        .angle();
  };
  const double before = site_error(pred, 10, 0), head_before = site_error(pred, 10, 4);
  std::vector<Pose> refined = pred;
  refine_poses(refined, imu, parse_location_set("lw_h"));
  EXPECT_NEAR(before, 0.44, 1e-6);
  // The minimum of 2θ'² + 0.1·|x|² (θ' = θ − |x| for small angles) leaves θ·0.1/2.1: 0.44 → ~0.02 rad.
  EXPECT_LT(site_error(refined, 10, 0), 0.1 * before);
  EXPECT_LT(site_error(refined, 10, 4), 0.1 * head_before);
  // Refined poses are as smooth as the prediction: jitter at most 1.2× the unrefined one.
  Motion unrefined_motion = truth25, refined_motion = truth25;
  unrefined_motion.frames = pred;
  refined_motion.frames = refined;
  const double jitter_before = pose_errors(test::default_body(), unrefined_motion, truth25).jitter;
  const double jitter_after = pose_errors(test::default_body(), refined_motion, truth25).jitter;
  EXPECT_LT(jitter_after, 1.2 * jitter_before);
  // Locations without a device are left alone.
  std::vector<Pose> only_head = pred;
  refine_poses(only_head, imu, parse_location_set("h"));
  EXPECT_EQ(only_head[10].rotations[18], pred[10].rotations[18]);
  std::vector<Pose> shorter(pred.begin(), pred.end() - 1);
  EXPECT_NE(error_of([&] { refine_poses(shorter, imu, parse_location_set("h")); }).find("poses but"),
            std::string::npos);
}

// Device orientations with 2° of independent noise per frame: without the temporal term the correction
// follows the noise into the pose; with the default weight the refined motion is smoother and its
// bone no further from the true one.
TEST(Refinement, SmoothingKeepsFrameToFrameNoiseOutOfThePose) {
  const Motion truth = test::walking_motion(60, 25, 0.0);
  const ImuSequence clean = synthesize_imus(test::default_body(), truth, kModelFps);
  ImuSequence noisy = clean;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 2.0 * M_PI / 180 / std::sqrt(3.0));
  for (auto& frame : noisy.orientation)
    for (auto& r : frame) r = r * axis_angle_to_matrix(Eigen::Vector3d(n(rng), n(rng), n(rng)));
  const Motion truth25 = resample(truth, kModelFps);
  std::vector<Pose> pred = truth25.frames;
  for (Pose& p : pred) p.rotations[18] = p.rotations[18] * axis_angle_to_matrix(Eigen::Vector3d(0.3, 0, 0));
  auto refined = [&](double smoothing) {
    RefineOptions o;
    o.smoothing_weight = smoothing;
    Motion m = truth25;
    m.frames = pred;
    refine_poses(m.frames, noisy, parse_location_set("lw"), o);
    return pose_errors(test::default_body(), m, truth25);
  };
  EXPECT_EQ(RefineOptions{}.smoothing_weight, 3.0);
  const PoseErrors rough = refined(0), smooth = refined(3);
  EXPECT_LT(smooth.jitter, 0.8 * rough.jitter) << rough.jitter << " → " << smooth.jitter;
  EXPECT_LT(smooth.bone_rotation_deg.at("lw"), rough.bone_rotation_deg.at("lw") + 0.5);
  EXPECT_LT(smooth.bone_rotation_deg.at("lw"), 5.0);
  RefineOptions bad;
  bad.smoothing_weight = -1;
  EXPECT_NE(error_of([&] { refine_poses(pred, noisy, parse_location_set("lw"), bad); }).find("must be >= 0"),
            std::string::npos);
}

}  // namespace
}  // namespace imuposer
