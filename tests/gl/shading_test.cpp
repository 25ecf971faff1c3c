// Colour contracts of the renderer: unlit pixels are exactly the mapped colour; lit pixels only
// change brightness, never hue; background and transparency; the colour maps; vertex error.
#include <gtest/gtest.h>

#include <cmath>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/gl/body_scene.h"
#include "imuposer/gl/colour_map.h"
#include "imuposer/gl/renderer.h"
#include "imuposer/gl/vertex_error.h"

namespace imuposer {
namespace {

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

double hue_deg(const std::uint8_t* p) {
  const double r = p[0], g = p[1], b = p[2];
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  if (mx - mn < 1e-9) return -1;
  double h = mx == r ? (g - b) / (mx - mn) : mx == g ? 2 + (b - r) / (mx - mn) : 4 + (r - g) / (mx - mn);
  h *= 60;
  return h < 0 ? h + 360 : h;
}

Image render(const Scene& s, AntiAliasing aa = AntiAliasing::none) {
  RenderSettings settings;
  settings.width = 320;
  settings.height = 240;
  settings.anti_aliasing = aa;
  return Renderer(GlBackend::automatic, settings).render(s);
}

TEST(Shading, UnlitPixelsAreExactlyTheMappedColourAndLitOnlyScalesBrightness) {
  const Eigen::Vector3f colour = map_colour(ColourMap::turbo, 0.3);
  const Eigen::MatrixX3f colours = colour.transpose().replicate(body().vertex_count(), 1);
  Scene scene = compose_bodies(body(), {identity_pose(24)}, {colours}, View::front, 320.0 / 240);
  scene.background = {0, 0, 0, 1};
  scene.floor = false;
  scene.shading = Shading::unlit;
  const Image unlit = render(scene);
  scene.shading = Shading::lit;
  const Image lit = render(scene);
  const std::uint8_t want[3] = {static_cast<std::uint8_t>(std::lround(colour[0] * 255)),
                                static_cast<std::uint8_t>(std::lround(colour[1] * 255)),
                                static_cast<std::uint8_t>(std::lround(colour[2] * 255))};
  long body_pixels = 0, checked = 0;
  for (int y = 0; y < unlit.height; ++y)
    for (int x = 0; x < unlit.width; ++x) {
      const std::uint8_t* u = unlit.at(x, y);
      if (u[0] == 0 && u[1] == 0 && u[2] == 0) continue;
      ++body_pixels;
      // Without anti-aliasing every covered pixel is the colour exactly (±1 for 8-bit rounding).
      for (int c = 0; c < 3; ++c) ASSERT_LE(std::abs(u[c] - want[c]), 1) << x << "," << y;
      const std::uint8_t* l = lit.at(x, y);
      if (std::max({l[0], l[1], l[2]}) < 60) continue;  // too dark for an 8-bit hue
      ++checked;
      EXPECT_NEAR(hue_deg(l), hue_deg(want), 3.0) << x << "," << y;
      for (int c = 0; c < 3; ++c) EXPECT_LE(l[c], want[c] + 1);
    }
  EXPECT_GT(body_pixels, 3000);
  EXPECT_GT(checked, body_pixels / 2);
}

TEST(Shading, TransparentBackgroundHasZeroAlphaAroundAnOpaqueBody) {
  Scene scene = compose_bodies(body(), {identity_pose(24)}, {}, View::front, 320.0 / 240);
  scene.background = {1, 1, 1, 0};
  scene.floor = false;
  const Image im = render(scene, AntiAliasing::fxaa);
  EXPECT_EQ(im.at(2, 2)[3], 0);
  EXPECT_EQ(im.at(160, 120)[3], 255);  // the torso
}

TEST(ColourMap, EndsAndMiddleAreThePublishedColours) {
  EXPECT_TRUE(map_colour(ColourMap::white_red, 0.0).isApprox(Eigen::Vector3f(1, 1, 1)));
  EXPECT_TRUE(map_colour(ColourMap::white_red, 1.0).isApprox(Eigen::Vector3f(1, 0, 0)));
  EXPECT_TRUE(map_colour(ColourMap::white_red, 0.5).isApprox(Eigen::Vector3f(1, 0.5f, 0.5f)));
  EXPECT_TRUE(map_colour(ColourMap::white_red, 7.0).isApprox(Eigen::Vector3f(1, 0, 0)));                  // clamps
  EXPECT_TRUE(map_colour(ColourMap::white_red, 0.1, 0.0, 0.2).isApprox(Eigen::Vector3f(1, 0.5f, 0.5f)));  // range
  EXPECT_NEAR(map_colour(ColourMap::viridis, 0.0)[0], 68 / 255.0f, 1e-6);
  EXPECT_NEAR(map_colour(ColourMap::viridis, 1.0)[1], 231 / 255.0f, 1e-6);
  EXPECT_GT(map_colour(ColourMap::turbo, 0.0)[2], map_colour(ColourMap::turbo, 0.0)[0]);  // dark blue-purple
  EXPECT_GT(map_colour(ColourMap::turbo, 1.0)[0], map_colour(ColourMap::turbo, 1.0)[2]);  // dark red
  EXPECT_THROW(parse_colour_map("jet"), InputError);
}

TEST(VertexError, IsRootAlignedDistance) {
  Vertices truth(2, 3), pred(2, 3);
  truth << 0, 0, 0, 1, 0, 0;
  pred << 5, 0, 0, 6, 1, 0;  // shifted by 5 in x; vertex 1 also 1 m off in y
  const Eigen::VectorXd e = vertex_error(pred, Eigen::Vector3d(5, 0, 0), truth, Eigen::Vector3d::Zero());
  EXPECT_NEAR(e[0], 0.0, 1e-12);
  EXPECT_NEAR(e[1], 1.0, 1e-12);
}

TEST(Camera, NamedViewsFrameTheBoundsAndRigsFollowAndOrbit) {
  const Bounds b{Eigen::Vector3d(-0.9, 0, -0.2), Eigen::Vector3d(0.9, 1.7, 0.2)};
  for (View v : {View::front, View::side, View::top}) {
    const Camera c = frame_view(v, b, 16.0 / 9);
    const Eigen::Matrix4f m = perspective_matrix(c, 16.0 / 9, 0.05, 100) * view_matrix(c);
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector4f p(corner & 1 ? 0.9f : -0.9f, corner & 2 ? 1.7f : 0.0f, corner & 4 ? 0.2f : -0.2f, 1.0f);
      const Eigen::Vector4f q = m * p;
      EXPECT_LT(std::abs(q.x() / q.w()), 1.0f) << static_cast<int>(v);  // every corner inside the image
      EXPECT_LT(std::abs(q.y() / q.w()), 1.0f) << static_cast<int>(v);
    }
  }
  EXPECT_GT(frame_view(View::front, b, 1.5).eye.z(), 1.0);  // front looks from +Z
  EXPECT_GT(frame_view(View::side, b, 1.5).eye.x(), 1.0);   // side from +X
  CameraRig rig;
  rig.mode = CameraRig::Mode::follow;
  const Eigen::Vector3d start(0, 1, 0), moved(2, 1, -1);
  const Camera c0 = rig.at(0, start, start, b, 1.5), c1 = rig.at(1, moved, start, b, 1.5);
  EXPECT_TRUE((c1.eye - c0.eye).isApprox(moved - start, 1e-12));
  rig.mode = CameraRig::Mode::orbit;
  rig.orbit_deg_per_s = 90;
  const Camera o = rig.at(1, start, start, b, 1.5);  // a quarter turn about the root
  const Eigen::Vector3d before = c0.eye - c0.target, after = o.eye - o.target;
  EXPECT_NEAR(before.x() * after.x() + before.z() * after.z(), 0.0, 1e-9);  // horizontally at right angles
  EXPECT_NEAR(before.y(), after.y(), 1e-12);
  rig.mode = CameraRig::Mode::fixed;
  EXPECT_TRUE(rig.at(5, moved, start, b, 1.5).eye.isApprox(c0.eye, 1e-12));
}

TEST(Renderer, RejectsBadSizes) {
  for (auto [w, h] : {std::pair{0, 0}, std::pair{100000, 100000}, std::pair{15, 100}}) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    EXPECT_THROW(Renderer(GlBackend::automatic, s), InputError) << w << "x" << h;
  }
  EXPECT_THROW(parse_view("back"), InputError);
  EXPECT_THROW(parse_gl_backend("glx"), InputError);
}

}  // namespace
}  // namespace imuposer
