// Root motion (issue 31): contact labels on hand-made foot tracks, velocity labels and cuts, and the fusion
// (RootTracker) on a synthetic walk whose steps are known from forward kinematics of its extreme poses.
#include "imuposer/scoring/root_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "imuposer/body/forward_kinematics.h"
#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

// A ball track: at `height` above y = 0, moving along +X at `speed` m/s from frame `from` on.
std::vector<Eigen::Vector3d> track(int frames, double fps, double height, double speed, int from = 0) {
  std::vector<Eigen::Vector3d> t;
  for (int f = 0; f < frames; ++f) t.emplace_back(speed * std::max(0, f - from) / fps, height, 0);
  return t;
}

TEST(FootContacts, NeedBothLowSpeedAndLowHeight) {
  const double fps = 25;
  FootTracks t;
  t.ball[0] = track(50, fps, 0.02, 1.0, 25);  // planted for 1 s, then swinging at 1 m/s
  t.ball[1] = track(50, fps, 0.02, 0.3);      // sliding slowly (0.3 m/s < kContactSpeed): still contact
  // The floor is the 5th percentile of both balls' heights: 0.02 here.
  EXPECT_NEAR(floor_height(t), 0.02, 1e-12);
  const auto c = foot_contacts(t, fps);
  // Frame 24's central difference still spans two planted samples; frame 25's spans 0.04 m: 0.5 m/s.
  for (int f = 0; f < 25; ++f) EXPECT_TRUE(c[f][0]) << f;
  for (int f = 25; f < 50; ++f) EXPECT_FALSE(c[f][0]) << f;
  for (int f = 0; f < 50; ++f) EXPECT_TRUE(c[f][1]) << f;
  // Still feet raised for frames 40–49: 5 cm above the floor (kContactHeight 6 cm) is contact, 7 cm is not.
  FootTracks high;
  high.ball[0] = track(50, fps, 0.0, 0.0);
  high.ball[1] = track(50, fps, 0.0, 0.0);
  for (int f = 40; f < 50; ++f) {
    high.ball[0][f].y() = 0.05;
    high.ball[1][f].y() = 0.07;
  }
  const auto h = foot_contacts(high, fps);
  EXPECT_TRUE(h[45][0]);
  EXPECT_FALSE(h[45][1]);
  EXPECT_TRUE(h[30][1]);
}

TEST(FootContacts, ThresholdsAreTheDocumentedOnes) {
  EXPECT_DOUBLE_EQ(kContactSpeed, 0.4);
  EXPECT_DOUBLE_EQ(kContactHeight, 0.06);
  FootTracks t;
  t.ball[0] = track(10, 25, 0, 0.39);
  t.ball[1] = track(10, 25, 0, 0.41);
  const auto c = foot_contacts(t, 25);
  EXPECT_TRUE(c[5][0]);
  EXPECT_FALSE(c[5][1]);
}

TEST(RootMotionLabels, VelocityIsInThePelvisHeadingFrameAndCutsAreZero) {
  const BodyModel& body = test::default_body();
  std::vector<Pose> frames;
  for (int f = 0; f < 30; ++f) {
    Pose p = identity_pose(24);
    p.rotations[0] = axis_angle_to_matrix(Eigen::Vector3d(0, std::numbers::pi / 2, 0));  // facing +X
    p.translation = Eigen::Vector3d(1.5 * f / 25.0, 0, 0);                               // walking along +X
    if (f == 0) p.translation = Eigen::Vector3d(0, 0, -3);  // a T-pose frame 3 m away (CMU's BVH): a cut
    frames.push_back(p);
  }
  const ModelMatrix l = root_motion_labels(body, frames, 25);
  ASSERT_EQ(l.rows(), 30);
  ASSERT_EQ(l.cols(), kRootOutputWidth);
  EXPECT_FALSE(root_cuts(frames, 25)[0]);
  EXPECT_TRUE(root_cuts(frames, 25)[1]);
  for (int c = 2; c < 5; ++c) EXPECT_EQ(l(1, c), 0.0f);  // the cut's step is no velocity
  for (int f = 2; f < 30; ++f) {                         // forward in the heading frame: +Z at 1.5 m/s
    EXPECT_NEAR(l(f, 2), 0.0, 1e-5) << f;
    EXPECT_NEAR(l(f, 3), 0.0, 1e-5) << f;
    EXPECT_NEAR(l(f, 4), 1.5, 1e-5) << f;
  }
}

// A walk in place: hips swinging ±A in antiphase (flexion about +X), the pelvis facing +Z.
Pose stride(double angle) {
  Pose p = identity_pose(24);
  p.rotations[1] = axis_angle_to_matrix(Eigen::Vector3d(angle, 0, 0));   // left hip
  p.rotations[2] = axis_angle_to_matrix(Eigen::Vector3d(-angle, 0, 0));  // right hip
  return p;
}

TEST(RootTracker, ASyntheticWalkTravelsItsKnownSteps) {
  const BodyModel& body = test::default_body();
  const double fps = 25, A = 0.35;
  const int period = 26, frames = 4 * period;  // 4 cycles, 8 steps; each extreme pose falls on a frame
  std::vector<Pose> poses;
  ModelMatrix root = ModelMatrix::Zero(frames + 1, kRootOutputWidth);
  for (int f = 0; f <= frames; ++f) {
    const double phase = 2 * std::numbers::pi * f / period;  // ~1 Hz
    poses.push_back(stride(A * std::cos(phase)));
    // Stance: the foot moving backward (−Z) relative to the pelvis over the step into frame f. A turn of +angle
    // about +X takes the hanging left leg back (its ball's z ≈ −L sin(angle)): it moves back while the angle
    // rises, i.e. while sin(phase) < 0 — judged half a frame earlier, inside the step.
    const bool left_back = std::sin(phase - std::numbers::pi / period) < 0;
    root(f, left_back ? 0 : 1) = 1.0f;
  }
  const std::vector<Eigen::Vector3d> q = track_root(body, poses, root, fps);
  // Each step moves the root by the stance ball's excursion between the extreme poses (forward kinematics).
  GlobalPose fwd, back;
  forward_kinematics(body.parents, body.rest_joints(), stride(-A), fwd);  // the left leg forward
  forward_kinematics(body.parents, body.rest_joints(), stride(A), back);  // the left leg back
  const double step = fwd.joints(kContactJoints[0], 2) - back.joints(kContactJoints[0], 2);
  ASSERT_GT(step, 0.3);
  EXPECT_NEAR(q.back().z() - q.front().z(), 8 * step, 0.01);
  EXPECT_NEAR(q.back().x() - q.front().x(), 0.0, 0.01);
  // The stance ball stays put in the world (to float rounding of the contact output: exact here).
  GlobalPose g;
  for (int f = 1; f <= frames; ++f) {
    const int k = root(f, 0) > 0.5 ? 0 : 1;
    if (root(f - 1, k) < 0.5) continue;  // the step where contact changes feet
    Pose a = poses[f - 1], b = poses[f];
    a.translation = q[f - 1];
    b.translation = q[f];
    forward_kinematics(body.parents, body.rest_joints(), a, g);
    const Eigen::Vector3d before = g.joints.row(kContactJoints[k]);
    forward_kinematics(body.parents, body.rest_joints(), b, g);
    const Eigen::Vector3d after = g.joints.row(kContactJoints[k]);
    EXPECT_NEAR(after.x(), before.x(), 1e-9) << f;
    EXPECT_NEAR(after.z(), before.z(), 1e-9) << f;
  }
}

TEST(RootTracker, WithoutContactTheVelocityIsTurnedByThePelvisHeading) {
  const BodyModel& body = test::default_body();
  std::vector<Pose> poses(26, identity_pose(24));
  for (Pose& p : poses) p.rotations[0] = axis_angle_to_matrix(Eigen::Vector3d(0, std::numbers::pi / 2, 0));
  ModelMatrix root = ModelMatrix::Zero(26, kRootOutputWidth);
  for (int f = 0; f < 26; ++f) root(f, 4) = 2.0f;  // forward 2 m/s, contacts 0
  const std::vector<Eigen::Vector3d> q = track_root(body, poses, root, 25);
  EXPECT_NEAR(q.back().x() - q.front().x(), 2.0, 1e-6);  // 1 s facing +X
  EXPECT_NEAR(q.back().z() - q.front().z(), 0.0, 1e-6);
  // The lowest foot vertex stands on y = 0.
  const SubsetSkinner feet(body, foot_vertices(body));
  Vertices v;
  GlobalPose g;
  Pose p = poses.back();
  p.translation = q.back();
  feet.skin(p, v, g);
  EXPECT_NEAR(v.col(1).minCoeff(), 0.0, 1e-9);
}

TEST(RootMotion, HasRootTranslationTellsTravelFromStandingStill) {
  Motion m;
  m.fps = 25;
  m.frames.assign(10, identity_pose(24));
  EXPECT_FALSE(has_root_translation(m));
  m.frames[5].translation.x() = 0.01;
  EXPECT_TRUE(has_root_translation(m));
}

}  // namespace
}  // namespace imuposer
