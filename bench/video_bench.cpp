// Comparison-video throughput at 1280×720 with two panels (truth | prediction coloured by error):
// render + compose + encode end to end (write_comparison_video, H.264 veryfast), beside the renderer
// alone (the same pair scenes) and the encoder alone (the same composed frame over and over), in the
// same run. Target on 2 cores: ≥ 40 frames/s end to end. Then three methods beside the truth with the
// difference panel (methods_video.h: 3 × 2 panels of 426 × 360, each drawn on its own): target ≥ 30 frames/s.
#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "imuposer/body/body_model_io.h"
#include "imuposer/figures/comparison_video.h"
#include "imuposer/figures/compositor.h"
#include "imuposer/figures/methods_video.h"
#include "imuposer/gl/body_scene.h"
#include "summary_reporter.h"

namespace {

using namespace imuposer;
constexpr int kFrames = 100, kW = 1280, kH = 720;

const BodyModel& body() {
  static const BodyModel b = load_body_or_default("");
  return b;
}

// A 4-second arm swing and its "prediction": the same with a lagging, damped elbow.
std::pair<Motion, Motion> motions() {
  Motion truth, pred;
  truth.fps = pred.fps = 25;
  for (int f = 0; f < kFrames; ++f) {
    Pose t;
    t.rotations.assign(24, Eigen::Matrix3d::Identity());
    Pose p = t;
    const double s = std::sin(f / 25.0 * 3.0);
    t.rotations[16] = Eigen::AngleAxisd(1.0 * s, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.rotations[18] = Eigen::AngleAxisd(0.8 + 0.5 * s, Eigen::Vector3d::UnitY()).toRotationMatrix();
    p.rotations[16] = Eigen::AngleAxisd(0.8 * s, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.rotations[18] = Eigen::AngleAxisd(0.5 + 0.3 * s, Eigen::Vector3d::UnitY()).toRotationMatrix();
    truth.frames.push_back(t);
    pred.frames.push_back(p);
  }
  return {truth, pred};
}

std::string out_path() {
  return (std::filesystem::temp_directory_path() / "imuposer_video_bench.mp4").string();
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark(
      "RenderOnly",
      [](benchmark::State& state) {
        const auto [truth, pred] = motions();
        Renderer renderer(GlBackend::automatic, {kW, kH, AntiAliasing::fxaa});
        Image frame;
        long n = 0;
        for (auto _ : state) {
          const int f = static_cast<int>(n++ % kFrames);
          renderer.render(compose_error_pair(body(), pred.frames[f], truth.frames[f], ColourMap::white_red, 0, 1,
                                             View::front, double(kW) / kH),
                          frame);
        }
        state.counters["frames_per_second"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
      })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(
      "EncodeOnly",
      [](benchmark::State& state) {
        const auto [truth, pred] = motions();
        Renderer renderer(GlBackend::automatic, {kW, kH, AntiAliasing::fxaa});
        Image frame = renderer.render(compose_error_pair(body(), pred.frames[10], truth.frames[10],
                                                         ColourMap::white_red, 0, 1, View::front, double(kW) / kH));
        long n = 0;
        for (auto _ : state) {
          VideoWriter w(out_path(), kW, kH);
          for (int f = 0; f < kFrames; ++f) w.write(frame);
          w.finish();
          n += kFrames;
        }
        state.counters["frames_per_second"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
      })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("ComposeOnly",
                               [](benchmark::State& state) {
                                 Image frame(kW, kH, 4);
                                 Compositor c(kW, kH);
                                 FrameOverlay o;
                                 o.combination = "lw_rp_h";
                                 o.devices = parse_location_set("lw_rp_h");
                                 o.mpjve_cm = 12.3;
                                 o.mpjpe_cm = 10.1;
                                 long n = 0;
                                 for (auto _ : state) {
                                   o.frame = static_cast<int>(n++);
                                   c.draw(frame, o);
                                 }
                                 state.counters["frames_per_second"] =
                                     benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
                               })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("EndToEnd",
                               [](benchmark::State& state) {
                                 const auto [truth, pred] = motions();
                                 ComparisonOptions o;
                                 o.combination = "lw_rp_h";
                                 long n = 0;
                                 for (auto _ : state) {
                                   write_comparison_video(body(), truth, pred, o, out_path());
                                   n += kFrames;
                                 }
                                 state.counters["frames_per_second"] =
                                     benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
                               })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("EndToEndThreeMethods",
                               [](benchmark::State& state) {
                                 const auto [truth, pred] = motions();
                                 Motion other = pred;  // a second and third method: the elbow lagging less, more
                                 for (std::size_t f = 0; f < other.frames.size(); ++f)
                                   other.frames[f].rotations[18] = truth.frames[(f + 3) % truth.frames.size()].rotations[18];
                                 MethodsVideoOptions o;
                                 o.video.combination = "lw_rp_h";
                                 o.difference = std::make_pair(0, 1);
                                 long n = 0;
                                 for (auto _ : state) {
                                   write_methods_video(body(), truth, {{"a", pred}, {"b", other}, {"c", truth}}, o,
                                                       out_path());
                                   n += kFrames;
                                 }
                                 state.counters["frames_per_second"] =
                                     benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
                               })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  return imuposer::bench::run_with_summary(argc, argv, [](imuposer::bench::Results& r) {
    std::filesystem::remove(out_path());
    const auto fps = [&](const char* name) { return r[name].counters["frames_per_second"]; };
    std::printf("\nsummary (1280x720, two panels, H.264 veryfast crf 20)\n");
    std::printf(
        "  renderer alone  %6.1f frames/s\n  compositor alone %6.1f frames/s\n  encoder alone   %6.1f frames/s\n",
        fps("RenderOnly"), fps("ComposeOnly"), fps("EncodeOnly"));
    const double e2e = fps("EndToEnd");
    std::printf("  end to end      %6.1f frames/s = %.2f x the renderer alone   target >= 40: %s\n", e2e,
                e2e / fps("RenderOnly"), e2e >= 40 ? "met" : "MISSED");
    const double three = fps("EndToEndThreeMethods");
    std::printf("  three methods + difference panel %6.1f frames/s = %.2f x one method   target >= 30: %s\n", three,
                three / e2e, three >= 30 ? "met" : "MISSED");
  });
}
