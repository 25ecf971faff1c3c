// Keyframed motions: keyframes are hit exactly, motion between them is smooth (continuous velocity,
// so virtual IMUs see no spikes), cycles repeat with their advance, the shipped samples parse, and bad
// files are refused naming the field.
#include "imuposer/motion/keyframe_motion.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

const char* kSwing = R"({"fps": 50, "repeat": 2, "advance": [0, 0, 1],
  "keyframes": [{"t": 0, "joints": {"left_elbow": [0, -0.2, 0]}, "translation": [0, 0, 0]},
                {"t": 0.5, "joints": {"left_elbow": [0, -1.2, 0]}, "translation": [0, 0.1, 0.5]},
                {"t": 1.0, "joints": {"left_elbow": [0, -0.2, 0]}, "translation": [0, 0, 1]}]})";

TEST(KeyframeMotion, HitsKeyframesSmoothlyAndRepeats) {
  const Motion m = parse_keyframe_motion(kSwing, body(), "swing");
  EXPECT_EQ(m.fps, 50);
  ASSERT_EQ(m.frame_count(), 101);  // two 1 s cycles at 50 fps, both ends included
  const int elbow = 18;
  const auto angle = [&](int f) { return matrix_to_axis_angle(m.frames[f].rotations[elbow]).y(); };
  EXPECT_NEAR(angle(0), -0.2, 1e-9);
  EXPECT_NEAR(angle(25), -1.2, 1e-9);
  EXPECT_NEAR(angle(75), -1.2, 1e-9);
  EXPECT_NEAR(m.frames[75].translation.z(), 1.5, 1e-9);  // second cycle advanced by 1 m
  EXPECT_NEAR(m.frames[100].translation.z(), 2.0, 1e-9);
  // Smooth: the second difference stays small everywhere, across the cycle boundary too.
  double worst = 0;
  for (int f = 1; f + 1 < m.frame_count(); ++f)
    worst = std::max(worst, std::abs(angle(f + 1) - 2 * angle(f) + angle(f - 1)));
  EXPECT_LT(worst, 0.02);
}

TEST(KeyframeMotion, ShippedSamplesParse) {
  std::vector<std::string> names;
  for (const auto& [name, text] : sample_motion_texts()) {
    const Motion m = parse_keyframe_motion(text, body(), name);
    EXPECT_GT(m.seconds(), 3.0) << name;
    names.push_back(name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"arm_raises", "jumping_jacks", "squats", "walking"}));
}

TEST(KeyframeMotion, BadFilesNameTheField) {
  const auto err = [](const std::string& text) {
    return test::error_of([&] { parse_keyframe_motion(text, body(), "k.json"); });
  };
  EXPECT_NE(err(R"({"keyframes": [{"t": 0}]})").find("at least two keyframes"), std::string::npos);
  EXPECT_NE(err(R"({"keyframes": [{"t": 0}, {"t": 0}]})").find("k.json:keyframes[1]:t"), std::string::npos);
  EXPECT_NE(err(R"({"keyframes": [{"t": 0}, {"t": 1, "joints": {"elbow": [0, 0, 0]}}]})").find("unknown joint 'elbow'"),
            std::string::npos);
  EXPECT_NE(err(R"({"fps": 0, "keyframes": []})").find("k.json:fps"), std::string::npos);
  EXPECT_NE(err("[1, 2]").find("expected an object"), std::string::npos);
}

}  // namespace
}  // namespace imuposer
