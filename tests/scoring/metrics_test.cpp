// Tests: the paper's metrics.
#include "imuposer/scoring/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "imuposer/core/rotation.h"
#include "imuposer/scoring/results.h"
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

TEST(Metrics, DeviceBonesAndSidedRegions) {
  const Motion truth = test::walking_motion(20, 25, 0.3);
  // 30° more at the left elbow: the left forearm (lw's device bone) is 30° off, the others are exact;
  // only the left arm's vertices move.
  Motion bent = truth;
  for (Pose& p : bent.frames)
    p.rotations[18] = p.rotations[18] * axis_angle_to_matrix(Eigen::Vector3d(0, 30 * std::numbers::pi / 180, 0));
  const PoseErrors e = pose_errors(test::default_body(), bent, truth);
  EXPECT_NEAR(e.bone_rotation_deg.at("lw"), 30.0, 1e-6);
  for (const char* l : {"rw", "lp", "rp", "h"}) EXPECT_NEAR(e.bone_rotation_deg.at(l), 0.0, 1e-6) << l;
  EXPECT_GT(e.region_mpjve_cm.at("left_arm"), 1.0);
  for (const char* r : {"right_arm", "left_leg", "right_leg"}) EXPECT_NEAR(e.region_mpjve_cm.at(r), 0.0, 1e-9) << r;
  // A heading turned by 25°: root-aligned MPJRE ignores it (the root is set to identity), but every
  // device bone's global rotation is 25° off.
  Motion turned = truth;
  for (Pose& p : turned.frames)
    p.rotations[0] = axis_angle_to_matrix(Eigen::Vector3d(0, 25 * std::numbers::pi / 180, 0)) * p.rotations[0];
  const PoseErrors h = pose_errors(test::default_body(), turned, truth);
  EXPECT_NEAR(h.mpjre_deg, 0.0, 1e-6);
  for (const char* l : {"lw", "rw", "lp", "rp", "h"}) EXPECT_NEAR(h.bone_rotation_deg.at(l), 25.0, 1e-6) << l;
  EXPECT_NEAR(h.pelvis_rotation_deg, 25.0, 1e-6);
  EXPECT_NEAR(h.pelvis_yaw_deg, 25.0, 1e-6);
  EXPECT_NEAR(e.pelvis_rotation_deg, 0.0, 1e-6);
  // A pelvis pitched forward 20°: its rotation is 20° off, its heading not at all.
  Motion pitched = truth;
  for (Pose& p : pitched.frames)
    p.rotations[0] = p.rotations[0] * axis_angle_to_matrix(Eigen::Vector3d(20 * std::numbers::pi / 180, 0, 0));
  const PoseErrors pe = pose_errors(test::default_body(), pitched, truth);
  EXPECT_NEAR(pe.pelvis_rotation_deg, 20.0, 1e-6);
  EXPECT_NEAR(pe.pelvis_yaw_deg, 0.0, 1e-6);
  // Frame-weighted means carry them.
  EXPECT_NEAR(mean_errors({e, h}).bone_rotation_deg.at("lw"), 27.5, 1e-6);
}

TEST(Results, DeviceUseComparesCombinationsWithAndWithoutTheDevice) {
  EvalResults r;
  auto errors = [](double lw_bone, double left_arm) {
    PoseErrors e;
    e.frames = 10;
    e.bone_rotation_deg = {{"lw", lw_bone}, {"rw", 1.0}, {"lp", 2.0}, {"rp", 3.0}, {"h", 4.0}};
    e.region_mpjve_cm = {{"left_arm", left_arm}, {"right_arm", 5.0}, {"left_leg", 6}, {"right_leg", 7}, {"head", 8}};
    return e;
  };
  r.combinations["lw"] = errors(4.0, 10.0);
  r.combinations["lw_h"] = errors(6.0, 12.0);
  r.combinations["rw"] = errors(60.0, 30.0);
  compute_device_use(r);
  const DeviceUse& lw = r.device_use.at("lw");
  EXPECT_EQ(lw.bone, "left_elbow");
  EXPECT_EQ(lw.region, "left_arm");
  EXPECT_EQ(lw.combinations_present, 2);
  EXPECT_EQ(lw.combinations_absent, 1);
  EXPECT_DOUBLE_EQ(lw.bone_rotation_deg_present, 5.0);
  EXPECT_DOUBLE_EQ(lw.bone_rotation_deg_absent, 60.0);
  EXPECT_DOUBLE_EQ(lw.region_mpjve_cm_present, 11.0);
  EXPECT_DOUBLE_EQ(lw.region_mpjve_cm_absent, 30.0);
  // No combination with lp: its "present" side is NaN, written as null, and read back.
  EXPECT_TRUE(std::isnan(r.device_use.at("lp").bone_rotation_deg_present));
  const std::string json = results_json(r);
  EXPECT_NE(json.find("\"device_use\""), std::string::npos);
  EXPECT_NE(json.find("\"present\": null"), std::string::npos);
  const EvalResults back = parse_results_json(json, "results.json");
  EXPECT_DOUBLE_EQ(back.device_use.at("lw").region_mpjve_cm_absent, 30.0);
  EXPECT_DOUBLE_EQ(back.combinations.at("lw_h").bone_rotation_deg.at("lw"), 6.0);
}

}  // namespace
}  // namespace imuposer
