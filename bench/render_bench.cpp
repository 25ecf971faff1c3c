// Rendering speed: a two-body scene (truth beside an error-coloured prediction) at 1280×720 and
// 1920×1080, read back to memory, at default quality and with each quality option changed, beside
// the raw baseline measured in the same run (the same triangles and anti-aliasing, flat colour, no
// lighting, shadows or floor). Targets (issue 3, 2 cores): ≥ 60 frames/s at 720p and ≥ 70 % of
// the baseline. Run: build/bin/render_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/pose_file.h"
#include "imuposer/core/rotation.h"
#include "imuposer/gl/body_scene.h"
#include "imuposer/gl/renderer.h"
#include "summary_reporter.h"

namespace {

using namespace imuposer;

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

struct Config {
  std::string name;
  AntiAliasing aa = AntiAliasing::fxaa;
  bool raw = false, shadows = true, floor = true;
};

const std::vector<Config>& configs() {
  static const std::vector<Config> c = {
      {"default", AntiAliasing::fxaa, false, true, true},   {"raw_baseline", AntiAliasing::fxaa, true, false, false},
      {"aa_none", AntiAliasing::none, false, true, true},   {"aa_msaa4", AntiAliasing::msaa4, false, true, true},
      {"aa_ssaa2", AntiAliasing::ssaa2, false, true, true}, {"no_shadows", AntiAliasing::fxaa, false, false, true},
      {"no_floor", AntiAliasing::fxaa, false, true, false}};
  return c;
}

void BM_Render(benchmark::State& state, Config config, int width, int height) {
  Pose bent = identity_pose(24);
  bent.rotations[18] = axis_angle_to_matrix(Eigen::Vector3d(0, -1.4, 0));
  bent.rotations[17] = axis_angle_to_matrix(Eigen::Vector3d(0, 0, -0.9));
  bent.rotations[4] = axis_angle_to_matrix(Eigen::Vector3d(1.1, 0, 0));
  Scene scene = compose_error_pair(body(), bent, identity_pose(24), ColourMap::white_red, 0, 1, View::front,
                                   static_cast<double>(width) / height);
  scene.shadows = config.shadows;
  scene.floor = config.floor;
  if (config.raw) {
    scene.shading = Shading::unlit;
    for (auto& b : scene.bodies) b.colours.resize(0, 3);
  }
  RenderSettings s;
  s.width = width;
  s.height = height;
  s.anti_aliasing = config.aa;
  Renderer renderer(GlBackend::automatic, s);
  Image im;
  for (auto _ : state) {
    renderer.render(scene, im);
    benchmark::DoNotOptimize(im.pixels.data());
  }
  state.SetLabel(renderer.gl_description().substr(0, 40));
}

}  // namespace

int main(int argc, char** argv) {
  for (const Config& c : configs())
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}})
      benchmark::RegisterBenchmark(("BM_Render/" + c.name + "/" + std::to_string(w) + "x" + std::to_string(h)).c_str(),
                                   BM_Render, c, w, h)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(1.0);
  return imuposer::bench::run_with_summary(argc, argv, [](imuposer::bench::Results& r) {
    auto fps = [&](const std::string& name) { return 1e3 / r[name].real_time; };  // real time is ms per frame
    for (const char* size : {"1280x720", "1920x1080"}) {
      if (!r.count(std::string("BM_Render/raw_baseline/") + size)) continue;  // filtered out
      const double base = fps(std::string("BM_Render/raw_baseline/") + size);
      std::printf("\n%s (two bodies, %d vertices each, read back): raw baseline %.1f frames/s\n", size,
                  body().vertex_count(), base);
      for (const Config& c : configs()) {
        if (c.raw || !r.count("BM_Render/" + c.name + "/" + size)) continue;
        const double f = fps("BM_Render/" + c.name + "/" + size);
        std::printf("  %-11s %6.1f frames/s = %5.1f %% of baseline\n", c.name.c_str(), f, 100 * f / base);
      }
    }
    if (!r.count("BM_Render/default/1280x720") || !r.count("BM_Render/raw_baseline/1280x720")) return;
    const double d = fps("BM_Render/default/1280x720"), b = fps("BM_Render/raw_baseline/1280x720");
    std::printf("\ntargets at 720p, default quality: >= 60 frames/s: %s (%.1f); >= 70 %% of baseline: %s (%.1f %%)\n",
                d >= 60 ? "met" : "MISSED", d, d >= 0.7 * b ? "met" : "MISSED", 100 * d / b);
  });
}
