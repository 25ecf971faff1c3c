// Tests: the facing angle of a motion, turning it, and facing it forward at its start.
#include "imuposer/motion/heading.h"

#include <gtest/gtest.h>

#include <cmath>

#include "imuposer/core/option_error.h"
#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

Motion one_frame(const Eigen::Matrix3d& pelvis, const Eigen::Vector3d& translation) {
  Motion m;
  m.fps = 25;
  Pose p;
  p.rotations.assign(24, Eigen::Matrix3d::Identity());
  p.rotations[0] = pelvis;
  p.translation = translation;
  m.frames.push_back(p);
  return m;
}

Eigen::Matrix3d yaw(double r) {
  return axis_angle_to_matrix(Eigen::Vector3d(0, r, 0));
}

TEST(Heading, FacingAngleIsTheTurnAboutUpAndIgnoresBendingForward) {
  EXPECT_NEAR(facing_angle(one_frame(Eigen::Matrix3d::Identity(), {0, 0, 0})), 0.0, 1e-12);
  EXPECT_NEAR(facing_angle(one_frame(yaw(M_PI / 2), {0, 0, 0})), M_PI / 2, 1e-12);  // facing +X
  EXPECT_NEAR(facing_angle(one_frame(yaw(-2.5), {0, 0, 0})), -2.5, 1e-12);
  // Bent forward 80° (about the body's left axis) or leaning sideways 30°: still facing where the turn says.
  const Eigen::Matrix3d bent = yaw(1.0) * axis_angle_to_matrix(Eigen::Vector3d(80 * M_PI / 180, 0, 0));
  EXPECT_NEAR(facing_angle(one_frame(bent, {0, 0, 0})), 1.0, 1e-12);
  const Eigen::Matrix3d lean = yaw(1.0) * axis_angle_to_matrix(Eigen::Vector3d(0, 0, 30 * M_PI / 180));
  EXPECT_NEAR(facing_angle(one_frame(lean, {0, 0, 0})), 1.0, 1e-12);
}

TEST(Heading, FaceForwardAtStartTurnsTheWholeMotionRigidly) {
  Motion m = test::walking_motion(50, 25, 0.3);
  m = rotate_heading(m, 2.2);
  const Motion f = face_forward_at_start(m);
  EXPECT_NEAR(facing_angle(f, 0), 0.0, 1e-12);
  // Every frame turned by the same angle: the facing difference and the distance travelled are kept.
  EXPECT_NEAR(
      std::remainder(facing_angle(f, 40) - facing_angle(f, 0) - (facing_angle(m, 40) - facing_angle(m, 0)), 2 * M_PI),
      0.0, 1e-9);
  EXPECT_NEAR((f.frames[40].translation - f.frames[0].translation).norm(),
              (m.frames[40].translation - m.frames[0].translation).norm(), 1e-12);
  EXPECT_NEAR(f.frames[10].translation.y(), m.frames[10].translation.y(), 1e-12);  // heights unchanged
  for (int j = 1; j < 24; ++j) EXPECT_TRUE(f.frames[7].rotations[j].isApprox(m.frames[7].rotations[j], 1e-15));
  EXPECT_TRUE(face_forward_at_start(Motion{}).frames.empty());
}

TEST(Heading, ModeNamesRoundTripAndABadOneIsNamed) {
  for (HeadingMode h : {HeadingMode::as_recorded, HeadingMode::calibrated, HeadingMode::random})
    EXPECT_EQ(parse_heading_mode(heading_mode_name(h)), h);
  try {
    parse_heading_mode("north");
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "heading");
    EXPECT_NE(std::string(e.what()).find("'north'"), std::string::npos);
  }
}

}  // namespace
}  // namespace imuposer
