// Tests: the paper's metrics.
#include "imuposer/scoring/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

using test::error_of;

TEST(Metrics, HandMadeCases) {
  const Motion truth = test::walking_motion(20, 25, 0.3);
  PoseErrors same = pose_errors(test::default_body(), truth, truth);
  EXPECT_NEAR(same.mpjre_deg, 0, 1e-9);
  EXPECT_NEAR(same.mpjpe_cm, 0, 1e-9);
  EXPECT_NEAR(same.mpjve_cm, 0, 1e-9);
  // A translation of the whole motion is removed by root alignment.
  Motion moved = truth;
  for (Pose& p : moved.frames) p.translation += Eigen::Vector3d(0.3, -0.1, 0.2);
  EXPECT_NEAR(pose_errors(test::default_body(), moved, truth).mpjve_cm, 0, 1e-9);
  // 30° more at the left elbow: its global rotation and those of the (identity-set) wrist and hand
  // below it are 30° off, 3 of 24 joints.
  Motion bent = truth;
  for (Pose& p : bent.frames)
    p.rotations[18] = p.rotations[18] * axis_angle_to_matrix(Eigen::Vector3d(0, 30 * std::numbers::pi / 180, 0));
  const PoseErrors e = pose_errors(test::default_body(), bent, truth);
  EXPECT_NEAR(e.mpjre_deg, 30.0 * 3 / 24, 1e-6);
  // Joint error: the wrist and hand swing by 2 sin(15°) times their distance to the elbow.
  const Vertices rest = test::default_body().rest_joints();
  const double expected = 2 * std::sin(15 * std::numbers::pi / 180) *
                          ((rest.row(20) - rest.row(18)).norm() + (rest.row(22) - rest.row(18)).norm()) / 24 * 100;
  EXPECT_NEAR(e.mpjpe_cm, expected, 1e-6);
  EXPECT_GT(e.region_mpjpe_cm.at("arms"), e.mpjpe_cm);
  EXPECT_NEAR(e.region_mpjpe_cm.at("legs"), 0, 1e-9);
  // Ignored joints do not count: a change at the left wrist (20) scores nothing.
  Motion wrist = truth;
  for (Pose& p : wrist.frames) p.rotations[20] = axis_angle_to_matrix(Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR(pose_errors(test::default_body(), wrist, truth).mpjve_cm, 0, 1e-9);
  // Jitter: a still prediction has none.
  Motion still = truth;
  for (Pose& p : still.frames) p = truth.frames[0];
  EXPECT_NEAR(pose_errors(test::default_body(), still, truth).jitter, 0, 1e-9);
  Motion shorter = truth;
  shorter.frames.pop_back();
  EXPECT_NE(error_of([&] {
              pose_errors(test::default_body(), shorter, truth);
            }).find("prediction has 19 frames, the truth 20"),
            std::string::npos);
}

}  // namespace
}  // namespace imuposer
