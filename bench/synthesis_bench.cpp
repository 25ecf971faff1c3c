// IMU synthesis throughput on one core: source frames per second through synthesize_imus (sites-only
// skinning, acceleration, resampling to 25 Hz), beside the same positions taken from full-mesh
// skinning in the same run. Target (issue 4): ≥ 1 million source frames/s per core.
// Run: taskset -c 0 build/bin/synthesis_bench
#include <benchmark/benchmark.h>

#include <cstdio>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/skinning.h"
#include "imuposer/core/rotation.h"
#include "imuposer/imu/imu_synthesis.h"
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

BENCHMARK(BM_SynthesizeImus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullMeshSitePositions)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return imuposer::bench::run_with_summary(argc, argv, [](imuposer::bench::Results& r) {
    const double s = r["BM_SynthesizeImus"].counters["items_per_second"],
                 f = r["BM_FullMeshSitePositions"].counters["items_per_second"];
    std::printf(
        "\nsynthesis: %.2f M source frames/s (sites-only) vs %.3f M (full mesh) = %.0f x; target >= 1 M/s: %s\n",
        s / 1e6, f / 1e6, s / f, s >= 1e6 ? "met" : "MISSED");
  });
}
