// Golden-image tests: fixed scenes rendered headless and compared with tests/golden/NAME.png within
// an explicit tolerance. On a mismatch the rendered image and a difference picture are written to
// the build folder. IMUPOSER_UPDATE_GOLDENS=1 rewrites the goldens instead (review them in the diff).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>

#include "imuposer/pose/body_model_io.h"
#include "imuposer/pose/error.h"
#include "imuposer/pose/pose_file.h"
#include "imuposer/renderer/body_scene.h"
#include "imuposer/renderer/image_diff.h"
#include "imuposer/renderer/image_io.h"
#include "imuposer/renderer/renderer.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
constexpr int kWidth = 640, kHeight = 360;
// Tolerance: a pixel differs when a channel is off by more than 24/255; at most 0.2 % may differ.
const ImageDiffTolerance kTolerance{24, 0.002};

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

Pose bent() { return read_pose_file(std::string(IMUPOSER_SOURCE_DIR) + "/samples/poses/bent.json", body()); }

struct GoldenScene {
  const char* name;
  std::function<Scene()> make;
};

const std::vector<GoldenScene>& golden_scenes() {
  const double aspect = static_cast<double>(kWidth) / kHeight;
  static const std::vector<GoldenScene> scenes = {
      {"rest_front", [=] { return compose_bodies(body(), {identity_pose(24)}, {}, View::front, aspect); }},
      {"bent_side", [=] { return compose_bodies(body(), {bent()}, {}, View::side, aspect); }},
      {"error_pair", [=] { return compose_error_pair(body(), identity_pose(24), bent(), ColourMap::white_red, 0, 1, View::front, aspect); }},
      {"two_bodies", [=] { return compose_bodies(body(), {identity_pose(24), bent()}, {}, View::front, aspect); }},
      {"transparent", [=] {
         Scene s = compose_bodies(body(), {bent()}, {}, View::front, aspect);
         s.background = {1, 1, 1, 0};
         s.floor = false;
         return s;
       }},
  };
  return scenes;
}

fs::path golden_path(const std::string& name) { return fs::path(IMUPOSER_SOURCE_DIR) / "tests" / "golden" / (name + ".png"); }

// Renders every golden scene with `backend` and compares (or, in update mode, rewrites).
void check_goldens(GlBackend backend, bool allow_update) {
  RenderSettings settings;
  settings.width = kWidth;
  settings.height = kHeight;
  Renderer renderer(backend, settings);
  const bool update = allow_update && std::getenv("IMUPOSER_UPDATE_GOLDENS") != nullptr;
  const fs::path out_dir = fs::path(IMUPOSER_BINARY_DIR) / "golden-results";
  fs::create_directories(out_dir);
  for (const GoldenScene& g : golden_scenes()) {
    Image image = renderer.render(g.make());
    if (std::string(g.name) != "transparent") image = image.with_channels(3);
    if (update) {
      write_png(image, golden_path(g.name).string());
      continue;
    }
    ASSERT_TRUE(fs::exists(golden_path(g.name))) << golden_path(g.name) << " missing: run with IMUPOSER_UPDATE_GOLDENS=1";
    const Image golden = read_png(golden_path(g.name).string());
    ASSERT_EQ(golden.width, image.width);
    ASSERT_EQ(golden.height, image.height);
    ASSERT_EQ(golden.channels, image.channels) << g.name;
    const ImageDiff d = compare_images(image, golden, kTolerance.threshold);
    if (!d.within(kTolerance)) {
      const std::string stem = (out_dir / (std::string(g.name) + "-" + to_string(backend))).string();
      write_png(image, stem + ".png");
      write_png(difference_image(image, golden, kTolerance.threshold), stem + ".diff.png");
      ADD_FAILURE() << g.name << " (" << to_string(backend) << "): " << d.fraction * 100 << " % of pixels differ (largest "
                    << d.largest << "); see " << stem << ".png and .diff.png";
    }
  }
}

TEST(Golden, OsmesaMatchesTheGoldenImages) { check_goldens(GlBackend::osmesa, true); }

TEST(Golden, EglRendersTheSameScenesWithinTolerance) {
  try {
    create_egl_context();
  } catch (const InputError& e) {
    GTEST_SKIP() << "EGL cannot start here (" << e.what() << "): EGL golden check skipped";
  }
  check_goldens(GlBackend::egl, false);
}

TEST(Golden, SameInputGivesTheSameBytes) {
  RenderSettings settings;
  settings.width = kWidth;
  settings.height = kHeight;
  Renderer renderer(GlBackend::osmesa, settings);
  const Scene scene = golden_scenes()[2].make();
  const Image a = renderer.render(scene), b = renderer.render(scene);
  EXPECT_EQ(a.pixels, b.pixels);
  Renderer again(GlBackend::osmesa, settings);
  EXPECT_EQ(again.render(scene).pixels, a.pixels);
}

}  // namespace
}  // namespace imuposer
