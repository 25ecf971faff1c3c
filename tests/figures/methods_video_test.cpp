// Several methods in one comparison (figures/methods_video.h): the panel layout rule, a golden frame of
// three methods with the difference panel at 720p (tests/golden/methods_frame.png), what each panel shows
// (its own error colours, the difference's signs), the video end to end, and bad input.
#include "imuposer/figures/methods_video.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "golden.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/body/pose_file.h"
#include "imuposer/video/video_reader.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

TEST(MethodPanels, OneRowWhileWideEnoughElseTwo) {
  // 1280×720: 3 panels of 426 px (≥ 0.45 × 720 = 324) in one row; 4 would be 320 px: 2 × 2 of 640 × 360.
  const std::vector<PanelRect> three = method_panel_layout(3, 1280, 720);
  ASSERT_EQ(three.size(), 3u);
  for (const PanelRect& r : three) {
    EXPECT_EQ(r.y, 0);
    EXPECT_EQ(r.w, 426);
    EXPECT_EQ(r.h, 720);
  }
  EXPECT_EQ(three[2].x, 852);
  const std::vector<PanelRect> four = method_panel_layout(4, 1280, 720);
  EXPECT_EQ(four[3].x, 640);
  EXPECT_EQ(four[3].y, 360);
  EXPECT_EQ(four[3].w, 640);
  EXPECT_EQ(four[3].h, 360);
  const std::vector<PanelRect> five = method_panel_layout(5, 1280, 720);  // 3 methods + the difference
  EXPECT_EQ(five[4].x, 426);
  EXPECT_EQ(five[4].y, 360);
  EXPECT_EQ(five[4].w, 426);
  // A wide frame keeps one row.
  EXPECT_EQ(method_panel_layout(5, 3000, 600)[4].y, 0);
}

// Three methods on a short clip: one exact (the truth itself), one with the left arm a little off (0.25 rad
// at the shoulder), one far off (1.2 rad).
struct Clip {
  Motion truth, near, far;
};
Motion arm_off(Motion m, double radians) {
  for (Pose& p : m.frames) p.rotations[16] = Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()) * p.rotations[16];
  return m;
}
Clip clip() {
  Clip c;
  c.truth = test::walking_motion(10, 25, 0.0);
  c.near = arm_off(c.truth, 0.25);
  c.far = arm_off(c.truth, 1.2);
  return c;
}

MethodsVideoOptions options() {
  MethodsVideoOptions o;
  o.video.gl = GlBackend::osmesa;
  o.video.combination = "lw_rp_h";
  o.video.title = "walk";
  o.difference = std::make_pair(1, 2);  // far − near: red where "far" is worse
  return o;
}

TEST(MethodsFrame, MatchesTheGoldenImage) {
  const Clip c = clip();
  MethodsFrames frames(body(), c.truth, {{"exact", c.truth}, {"near", c.near}, {"far", c.far}}, options());
  Image image;
  frames.draw(5, image);
  ASSERT_EQ(image.width, 1280);
  ASSERT_EQ(image.height, 720);
  test::update_or_compare(image.with_channels(3), "methods_frame");
}

TEST(MethodsFrame, EachPanelShowsItsOwnErrorAndTheDifferenceItsSign) {
  const Clip c = clip();
  MethodsFrames frames(body(), c.truth, {{"exact", c.truth}, {"near", c.near}, {"far", c.far}}, options());
  ASSERT_EQ(frames.errors().size(), 3u);
  EXPECT_NEAR(frames.errors()[0].mpjve_cm, 0.0, 1e-9);
  EXPECT_GT(frames.errors()[2].mpjve_cm, frames.errors()[1].mpjve_cm);
  Image image;
  frames.draw(5, image);
  // Count strongly red pixels (r high, g and b low) and strongly blue ones in a panel's body area.
  const std::vector<PanelRect> layout = method_panel_layout(5, 1280, 720);
  const auto count = [&](const PanelRect& r, bool red) {
    long n = 0;
    for (int y = r.y + r.h / 5; y < r.y + r.h - r.h / 8; ++y)
      for (int x = r.x; x < r.x + r.w - r.w / 5; ++x) {  // left of the colour bar
        const std::uint8_t* p = image.at(x, y);
        const bool is_red = p[0] > 150 && p[1] < 110 && p[2] < 110, is_blue = p[2] > 130 && p[0] < 90;
        n += red ? is_red : is_blue;
      }
    return n;
  };
  EXPECT_EQ(count(layout[1], true), 0) << "the exact method's panel has no error colour";
  EXPECT_GT(count(layout[3], true), count(layout[2], true)) << "the far method is redder than the near one";
  EXPECT_GT(count(layout[4], true), 60) << "the difference panel: far is worse (red)";
  EXPECT_LT(count(layout[4], false), count(layout[4], true) / 10) << "hardly any blue: far is nowhere better";
}

TEST(MethodsVideo, WritesEveryFrameAndRefusesBadInput) {
  const fs::path dir = test::scratch_dir();
  const Clip c = clip();
  MethodsVideoOptions o = options();
  o.video.width = 320;
  o.video.height = 180;
  const std::vector<PoseErrors> e =
      write_methods_video(body(), c.truth, {{"near", c.near}, {"far", c.far}}, [&] {
        MethodsVideoOptions two = o;
        two.difference = std::make_pair(0, 1);
        return two;
      }(), (dir / "m.mp4").string());
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(read_video((dir / "m.mp4").string()).frames, 10);
  Motion shorter = c.near;
  shorter.frames.pop_back();
  EXPECT_NE(test::error_of([&] { MethodsFrames(body(), c.truth, {{"short", shorter}}, o); }).find("method 'short': 9 frames"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] {
              MethodsFrames(body(), c.truth, {{"a", c.near}, {"b", c.near}, {"c", c.near}, {"d", c.near}, {"e", c.near}}, o);
            }).find("at most 4"),
            std::string::npos);
  o.difference = std::make_pair(0, 0);
  EXPECT_NE(test::error_of([&] { MethodsFrames(body(), c.truth, {{"a", c.near}, {"b", c.far}}, o); })
                .find("two different methods"),
            std::string::npos);
  o.difference = std::make_pair(0, 5);
  EXPECT_NE(test::error_of([&] { MethodsFrames(body(), c.truth, {{"a", c.near}, {"b", c.far}}, o); })
                .find("two different methods"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "x.mp4"));
}

}  // namespace
}  // namespace imuposer
