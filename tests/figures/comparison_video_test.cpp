// The composed comparison frame: a golden image at 720p (tests/golden/composed_frame.png; the same
// tolerance and update switch as the renderer's goldens), the pictogram's dots, and a comparison
// video end to end (frames, per-frame metrics, bad input).
#include "imuposer/figures/comparison_video.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "golden.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/body/pose_file.h"
#include "imuposer/core/image_diff.h"
#include "imuposer/core/image_io.h"
#include "imuposer/figures/compositor.h"
#include "imuposer/gl/body_scene.h"
#include "imuposer/video/video_reader.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

Pose bent() {
  return read_pose_file(std::string(IMUPOSER_SOURCE_DIR) + "/samples/poses/bent.json", body());
}

FrameOverlay overlay() {
  FrameOverlay o;
  o.combination = "lw_rp_h";
  o.devices = parse_location_set("lw_rp_h");
  o.frame = 41;
  o.frames = 250;
  o.time_s = 41 / 25.0;
  o.mpjve_cm = 12.34;
  o.mpjpe_cm = 10.5;
  return o;
}

TEST(ComposedFrame, MatchesTheGoldenImage) {
  Renderer renderer(GlBackend::osmesa, {1280, 720, AntiAliasing::fxaa});
  Image image = renderer.render(
      compose_error_pair(body(), identity_pose(24), bent(), ColourMap::white_red, 0, 1, View::front, 1280.0 / 720));
  Compositor(1280, 720).draw(image, overlay());
  image = image.with_channels(3);
  test::update_or_compare(image, "composed_frame");
}

TEST(ComposedFrame, PictogramLightsExactlyTheDeviceLocations) {
  // On a white frame at 720p the dots sit at fixed places (compositor.cpp): red where a device is.
  const auto dot = [](const Image& im, double dx, double dy) {
    return im.at(static_cast<int>(52 + dx * 90), static_cast<int>(62 + dy * 90));
  };
  for (const char* combo : {"lw_rp_h", "rw", "lp_rp"}) {
    Image im(1280, 720, 3);
    std::fill(im.pixels.begin(), im.pixels.end(), 255);
    FrameOverlay o = overlay();
    o.combination = combo;
    o.devices = parse_location_set(combo);
    Compositor(1280, 720).draw(im, o);
    const struct {
      Location l;
      double dx, dy;
    } dots[] = {{Location::lw, 0.25, 0.50},
                {Location::rw, -0.25, 0.50},
                {Location::lp, 0.10, 0.62},
                {Location::rp, -0.10, 0.62},
                {Location::h, 0.0, 0.12}};
    for (const auto& d : dots) {
      const std::uint8_t* p = dot(im, d.dx, d.dy);
      const bool red = p[0] > 180 && p[1] < 80 && p[2] < 80;
      EXPECT_EQ(red, o.devices.has(d.l)) << combo << " location " << static_cast<int>(d.l);
    }
  }
}

TEST(ComparisonVideo, WritesEveryFrameAndRefusesMismatchedMotions) {
  const fs::path dir = test::scratch_dir();
  Motion truth = test::walking_motion(20, 25, 0.0), pred = test::walking_motion(20, 25, 0.7);
  ComparisonOptions o;
  o.width = 320;
  o.height = 180;
  o.combination = "lw";
  const PoseErrors e = write_comparison_video(body(), truth, pred, o, (dir / "c.mp4").string());
  EXPECT_EQ(e.frame_mpjve_cm.size(), 20u);
  EXPECT_GT(e.mpjve_cm, 0.0);
  const VideoInfo info = read_video((dir / "c.mp4").string());
  EXPECT_EQ(info.frames, 20);
  EXPECT_EQ(info.width, 320);
  pred.frames.pop_back();
  EXPECT_NE(test::error_of([&] {
              write_comparison_video(body(), truth, pred, o, (dir / "d.mp4").string());
            }).find("the truth has 20 frames, the prediction 19"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "d.mp4"));
}

}  // namespace
}  // namespace imuposer
