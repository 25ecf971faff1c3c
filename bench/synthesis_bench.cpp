// IMU synthesis throughput on one core: source frames per second through synthesize_imus (sites-only
// skinning, acceleration, resampling to 25 Hz), beside the same positions taken from full-mesh
// skinning in the same run. Target (issue 4): ≥ 1 million source frames/s per core.
// Issue 32's augmentations, per use of one 5 s training window (125 frames at 25 Hz): tempo by resampling
// the window's IMUs (change_tempo, what training does) against resynthesizing the window's 600 source
// frames at the new tempo (what putting tempo in synth per window use would cost); placement on the
// window; one proportioned body (drawn per sequence in synth). Training runs ~100 windows/s on one
// core (docs/accuracy.md), i.e. ~10 ms a window: the summary gives each cost as a share of that.
// Run: taskset -c 0 build/bin/synthesis_bench
#include <benchmark/benchmark.h>

#include <cstdio>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/skinning.h"
#include "imuposer/core/rotation.h"
#include "imuposer/body/body_family.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/imu/placement.h"
#include "imuposer/imu/tempo.h"
#include "summary_reporter.h"

namespace {

using namespace imuposer;

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

// 10 s of varied motion at 120 Hz.
const Motion& motion() {
  static const Motion m = [] {
    Motion out;
    out.fps = 120;
    for (int f = 0; f < 1200; ++f) {
      Pose p = identity_pose(24);
      for (int j = 0; j < 24; ++j)
        p.rotations[j] =
            axis_angle_to_matrix(Eigen::Vector3d(0.4 * std::sin(0.05 * f + j), 0.3 * std::cos(0.03 * f + 2 * j), 0.1));
      p.translation = Eigen::Vector3d(0.01 * f, 0, 0);
      out.frames.push_back(p);
    }
    return out;
  }();
  return m;
}

void BM_SynthesizeImus(benchmark::State& state) {
  for (auto _ : state) {
    ImuSequence s = synthesize_imus(body(), motion());
    benchmark::DoNotOptimize(s.acceleration.data());
  }
  state.SetItemsProcessed(state.iterations() * motion().frame_count());
}

// Baseline: the site positions read from a full-mesh skin of every frame.
void BM_FullMeshSitePositions(benchmark::State& state) {
  const Skinner skinner(body());
  Vertices v;
  GlobalPose g;
  const int lw = body().sites.at("lw");
  for (auto _ : state) {
    double sum = 0;
    for (const Pose& p : motion().frames) {
      skinner.skin(p, v, g);
      sum += v(lw, 0);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * motion().frame_count());
}

// One window's source: 5 s of the motion at 120 Hz (600 frames), and its IMUs at 25 Hz.
const Motion& window_motion() {
  static const Motion m = [] {
    Motion w = motion();
    w.frames.resize(600);
    return w;
  }();
  return m;
}
const ImuSequence& window_imus() {
  static const ImuSequence s = synthesize_imus(body(), window_motion());
  return s;
}

void BM_WindowTempoResampled(benchmark::State& state) {
  for (auto _ : state) {
    ImuSequence s = change_tempo(window_imus(), 1.25, 125);
    benchmark::DoNotOptimize(s.acceleration.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_WindowTempoResynthesized(benchmark::State& state) {
  Motion faster = window_motion();
  faster.fps *= 1.25;
  for (auto _ : state) {
    ImuSequence s = synthesize_imus(body(), faster);
    benchmark::DoNotOptimize(s.acceleration.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_WindowPlacement(benchmark::State& state) {
  std::mt19937_64 rng(1);
  const PlacementModel m = PlacementModel::defaults();
  for (auto _ : state) {
    ImuSequence s = window_imus();
    apply_placement(s, draw_placement(m, rng));
    benchmark::DoNotOptimize(s.acceleration.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ProportionedBody(benchmark::State& state) {
  std::mt19937_64 rng(1);
  for (auto _ : state) {
    BodyModel b = proportioned_body(body(), draw_proportions(rng));
    benchmark::DoNotOptimize(b.v_template.data());
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_SynthesizeImus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WindowTempoResampled)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WindowTempoResynthesized)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WindowPlacement)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ProportionedBody)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FullMeshSitePositions)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return imuposer::bench::run_with_summary(argc, argv, [](imuposer::bench::Results& r) {
    const double s = r["BM_SynthesizeImus"].counters["items_per_second"],
                 f = r["BM_FullMeshSitePositions"].counters["items_per_second"];
    std::printf(
        "\nsynthesis: %.2f M source frames/s (sites-only) vs %.3f M (full mesh) = %.0f x; target >= 1 M/s: %s\n",
        s / 1e6, f / 1e6, s / f, s >= 1e6 ? "met" : "MISSED");
    const double resampled = 1e3 / r["BM_WindowTempoResampled"].counters["items_per_second"],
                 resynthesized = 1e3 / r["BM_WindowTempoResynthesized"].counters["items_per_second"],
                 placed = 1e3 / r["BM_WindowPlacement"].counters["items_per_second"],
                 proportioned = 1e3 / r["BM_ProportionedBody"].counters["items_per_second"];
    std::printf(
        "augmentation per window use (ms): tempo resampled %.3f vs resynthesized %.3f (%.0f x); placement %.3f; "
        "share of a ~10 ms training window: tempo %.1f %%, resynthesis %.1f %%, placement %.1f %%; "
        "a proportioned body %.2f ms (once per sequence in synth)\n",
        resampled, resynthesized, resynthesized / resampled, placed, resampled / 10 * 100, resynthesized / 10 * 100,
        placed / 10 * 100, proportioned);
  });
}
