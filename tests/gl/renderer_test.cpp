// Golden-image tests: fixed scenes rendered headless and compared with tests/golden/NAME.png within
// an explicit tolerance (golden.h: update_or_compare; IMUPOSER_UPDATE_GOLDENS=1 rewrites them).
#include "imuposer/gl/renderer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>

#include "golden.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/body/pose_file.h"
#include "imuposer/core/error.h"
#include "imuposer/core/image_diff.h"
#include "imuposer/core/image_io.h"
#include "imuposer/gl/body_scene.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
constexpr int kWidth = 640, kHeight = 360;

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

Pose bent() {
  return read_pose_file(std::string(IMUPOSER_SOURCE_DIR) + "/samples/poses/bent.json", body());
}

struct GoldenScene {
  const char* name;
  std::function<Scene()> make;
};

const std::vector<GoldenScene>& golden_scenes() {
  const double aspect = static_cast<double>(kWidth) / kHeight;
  static const std::vector<GoldenScene> scenes = {
      {"rest_front", [=] { return compose_bodies(body(), {identity_pose(24)}, {}, View::front, aspect); }},
      {"bent_side", [=] { return compose_bodies(body(), {bent()}, {}, View::side, aspect); }},
      {"error_pair",
       [=] {
         return compose_error_pair(body(), identity_pose(24), bent(), ColourMap::white_red, 0, 1, View::front, aspect);
       }},
      {"two_bodies",
       [=] {
         return compose_bodies(body(), {identity_pose(24), bent()}, {}, View::front, aspect);
       }},
      {"transparent",
       [=] {
         Scene s = compose_bodies(body(), {bent()}, {}, View::front, aspect);
         s.background = {1, 1, 1, 0};
         s.floor = false;
         return s;
       }},
  };
  return scenes;
}

// Renders every golden scene with `backend` and compares (or, in update mode, rewrites).
void check_goldens(GlBackend backend, bool allow_update) {
  RenderSettings settings;
  settings.width = kWidth;
  settings.height = kHeight;
  Renderer renderer(backend, settings);
  for (const GoldenScene& g : golden_scenes()) {
    Image image = renderer.render(g.make());
    if (std::string(g.name) != "transparent") image = image.with_channels(3);
    test::update_or_compare(image, g.name, test::kGoldenTolerance, to_string(backend), allow_update);
  }
}

TEST(Golden, OsmesaMatchesTheGoldenImages) {
  check_goldens(GlBackend::osmesa, true);
}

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
