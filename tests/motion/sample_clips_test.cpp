// Tests: the embedded real motion-capture sample clips (samples/mocap) — the demo's sequences.
#include "imuposer/motion/sample_clips.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "imuposer/body/forward_kinematics.h"
#include "imuposer/core/npz.h"
#include "test_support.h"

namespace imuposer {
namespace {

TEST(SampleClips, SevenRealClipsAt60HzStoredAsFloat32WithFeetOnTheFloor) {
  std::vector<std::string> names;
  for (const auto& [name, bytes] : sample_clip_files()) {
    names.push_back(name);
    const NpzArchive a = read_npz_bytes(bytes, name);
    EXPECT_EQ(a.at("poses").dtype, DType::f32) << name;  // compact: float32
    EXPECT_EQ(a.at("trans").dtype, DType::f32) << name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"arm_circles", "jog", "kick", "reach", "squat", "throw", "walk"}));
  const BodyModel body = test::default_body();
  const Vertices rest = body.rest_joints();
  GlobalPose g;
  for (const auto& [name, m] : sample_clips()) {
    EXPECT_EQ(m.fps, 60.0) << name;
    EXPECT_GE(m.seconds(), 1.5) << name;
    EXPECT_LE(m.seconds(), 3.5) << name;
    // Retargeted onto SMPL with the floor at y = 0: the lower foot is near the floor in most frames.
    int grounded = 0;
    for (const Pose& p : m.frames) {
      forward_kinematics(body.parents, rest, p, g);
      const double foot = std::min(g.joints(10, 1), g.joints(11, 1));
      if (foot > -0.05 && foot < 0.15) ++grounded;
    }
    EXPECT_GT(grounded, m.frame_count() / 2) << name;
  }
}

}  // namespace
}  // namespace imuposer
