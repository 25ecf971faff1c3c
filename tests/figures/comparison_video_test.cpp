// The composed comparison frame: a golden image at 720p (tests/golden/composed_frame.png; the same
// tolerance and update switch as the renderer's goldens), the pictogram's dots, and a comparison
// video end to end (frames, per-frame metrics, bad input).
#include "imuposer/figures/comparison_video.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "golden.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/body/pose_file.h"
#include "imuposer/core/image_diff.h"
#include "imuposer/core/image_io.h"
#include "imuposer/figures/compositor.h"
#include "imuposer/gl/body_scene.h"
#include "imuposer/scoring/root_motion.h"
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
  o.error_max_m = 1.0;  // as the golden's error pair (compose_error_pair … 0, 1 …)
  return o;
}

// The bounding box of the pixels where a and b differ: {x0, y0, x1, y1}, or x0 > x1 when none.
std::array<int, 4> changed_box(const Image& a, const Image& b) {
  std::array<int, 4> box{a.width, a.height, -1, -1};
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (std::memcmp(a.at(x, y), b.at(x, y), 3) != 0)
        box = {std::min(box[0], x), std::min(box[1], y), std::max(box[2], x), std::max(box[3], y)};
  return box;
}

TEST(ComposedFrame, TheSequencesTitleSitsBottomLeftAboveTheTime) {
  Image plain(1280, 720, 3);
  std::fill(plain.pixels.begin(), plain.pixels.end(), 255);
  Image titled = plain;
  Compositor c(1280, 720);
  c.draw(plain, overlay());
  FrameOverlay o = overlay();
  o.title = "walk_02";
  c.draw(titled, o);
  const auto box = changed_box(plain, titled);
  ASSERT_LE(box[0], box[2]) << "the title changed nothing";
  EXPECT_GE(box[0], 18);
  EXPECT_LE(box[2], 200);                 // "walk_02" at 20 px: ~90 px wide
  EXPECT_GE(box[1], 720 - 52 - 20);       // its baseline at 52 px above the bottom
  EXPECT_LE(box[3], 720 - 52 + 6);        // clear of the time line (24 px above the bottom)
}

TEST(ComposedFrame, TextStaysLegibleInSmallFrames) {
  // At 360p the overlay's unit is 0.5^0.6 ≈ 0.66, not 0.5: the 24-unit panel label is ~16 px high,
  // its capitals ~11 px. Measured: the rows the label "Ground truth" inks (white frame, top band).
  Image im(640, 360, 3);
  std::fill(im.pixels.begin(), im.pixels.end(), 255);
  Compositor(640, 360).draw(im, overlay());
  int first = -1, last = -1;
  for (int y = 0; y < 45; ++y)
    for (int x = 100; x < 220; ++x)
      if (im.at(x, y)[0] < 128) {
        if (first < 0) first = y;
        last = y;
      }
  ASSERT_GE(first, 0);
  EXPECT_GE(last - first + 1, 10);  // capitals plus the descender of "G"…"h": ≥ 10 rows (7 at a linear scale)
}

TEST(ComposedFrame, MatchesTheGoldenImage) {
  Renderer renderer(GlBackend::osmesa, {1280, 720, AntiAliasing::fxaa});
  Image image = renderer.render(
      compose_error_pair(body(), identity_pose(24), bent(), ColourMap::white_red, 0, 1, View::front, 1280.0 / 720));
  Compositor(1280, 720).draw(image, overlay());
  image = image.with_channels(3);
  test::update_or_compare(image, "composed_frame");
}

// World mode (issue 31): each body at its own root, the top-view path inset; a golden image at 720p
// (tests/golden/world_frame.png).
Scene world_scene(const Eigen::Vector3d& shift, bool world_tiles) {
  Pose truth = bent(), predicted = identity_pose(24);
  truth.translation = Eigen::Vector3d(0.4, 0, 0.3) + shift;
  predicted.translation = Eigen::Vector3d(0.6, 0, 0.1) + shift;
  Scene s = compose_world_pair(body(), predicted, truth, ColourMap::white_red, 0, 1, View::front, 1280.0 / 720);
  s.floor_world_tiles = world_tiles;
  return s;
}

TEST(WorldFrame, MatchesTheGoldenImage) {
  Renderer renderer(GlBackend::osmesa, {1280, 720, AntiAliasing::fxaa});
  Image image = renderer.render(world_scene(Eigen::Vector3d::Zero(), true));
  FrameOverlay o = overlay();
  for (int f = 0; f < 50; ++f) {  // a walk bending left, the prediction drifting out and short
    const double t = f / 25.0;
    o.truth_path.emplace_back(0.4 * std::sin(t), 1.2 * t);
    o.predicted_path.emplace_back(0.5 * std::sin(t) + 0.1 * t, 1.0 * t);
  }
  o.frame = 35;
  Compositor(1280, 720).draw(image, o);
  image = image.with_channels(3);
  test::update_or_compare(image, "world_frame");
}

TEST(WorldFrame, PlaceInWorldMeetsTheTruthAfterItsCutAndStandsItOnTheFloor) {
  Motion truth, predicted;
  truth.fps = predicted.fps = 25;
  for (int f = 0; f < 30; ++f) {
    Pose t = identity_pose(24), p = identity_pose(24);
    t.translation = Eigen::Vector3d(2 + 0.04 * f, 0.1, 1);
    p.translation = Eigen::Vector3d(0, 0.3, 0.05 * f);
    truth.frames.push_back(t);
    predicted.frames.push_back(p);
  }
  truth.frames[0].translation = Eigen::Vector3d(-3, 0.1, -3);  // a T-pose frame metres away: a cut into frame 1
  place_in_world(body(), truth, predicted);
  EXPECT_NEAR(predicted.frames[1].translation.x(), truth.frames[1].translation.x(), 1e-12);
  EXPECT_NEAR(predicted.frames[1].translation.z(), truth.frames[1].translation.z(), 1e-12);
  EXPECT_NEAR(predicted.frames[1].translation.y(), 0.3, 1e-12);  // the prediction's height is its own
  EXPECT_NEAR(foot_floor(body(), truth.frames), 0.0, 1e-9);      // the truth's feet on y = 0
  EXPECT_NEAR(predicted.frames[29].translation.z() - predicted.frames[1].translation.z(), 0.05 * 28, 1e-12);
}

TEST(WorldFrame, TheFloorsCheckerIsFixedToTheWorld) {
  // Bodies and camera moved together by two squares (1 m) look the same; by half a square, the floor differs.
  // Root-centred scenes' checker moves with the bodies: half a square looks the same too.
  Renderer renderer(GlBackend::osmesa, {320, 180, AntiAliasing::none});
  const auto shot = [&](const Eigen::Vector3d& d, bool world) {
    Scene s = world_scene(d, world);
    Scene base = world_scene(Eigen::Vector3d::Zero(), world);
    s.camera = base.camera;
    s.camera.eye += d;
    s.camera.target += d;
    return renderer.render(s).with_channels(3);
  };
  const Image here = shot(Eigen::Vector3d::Zero(), true);
  EXPECT_LE(compare_images(here, shot({1.0, 0, 0}, true), 8).differing, 40);
  EXPECT_GT(compare_images(here, shot({0.25, 0, 0}, true), 8).differing, 2000);
  EXPECT_LE(compare_images(shot(Eigen::Vector3d::Zero(), false), shot({0.25, 0, 0}, false), 8).differing, 40);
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
