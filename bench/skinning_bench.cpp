// Skinning speed on one core: full linear blend skinning of the default body and sites-only skinning
// (the six IMU sites), beside a baseline measured in the same run: one rigid transform of every
// vertex (the memory traffic of a full skin without the blending). Targets (issue 2): full ≤ 0.2 ms
// and sites-only ≤ 5 µs per frame. Run: build/bin/skinning_bench
#include <benchmark/benchmark.h>

#include <cstdio>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/skinning.h"
#include "imuposer/core/rotation.h"
#include "summary_reporter.h"

namespace {

using namespace imuposer;

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

// A varied pose per frame index, so nothing is constant-folded or cached between iterations.
Pose pose_for(int frame) {
  Pose p = identity_pose(body().joint_count());
  for (int j = 0; j < body().joint_count(); ++j)
    p.rotations[j] = axis_angle_to_matrix(
        Eigen::Vector3d(0.3 * std::sin(0.1 * frame + j), 0.2 * std::cos(0.07 * frame + 2 * j), 0.1));
  p.translation = Eigen::Vector3d(0.01 * frame, 0, 0);
  return p;
}

void BM_RigidTransformBaseline(benchmark::State& state) {
  const Vertices& v = body().v_template;
  Vertices out(v.rows(), 3);
  int f = 0;
  for (auto _ : state) {
    const Eigen::Matrix3d R = axis_angle_to_matrix(Eigen::Vector3d(0.1 * (f++ % 10), 0.2, 0.3));
    const Eigen::RowVector3d t(0.01, 0.02, 0.03);
    for (Eigen::Index i = 0; i < v.rows(); ++i) out.row(i) = v.row(i) * R.transpose() + t;
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["vertices"] = static_cast<double>(v.rows());
}

// Poses 64 varied frames in turn with `skinner` (Skinner or SubsetSkinner).
template <typename SkinnerT>
void run_skinning(benchmark::State& state, const SkinnerT& skinner) {
  Vertices out;
  GlobalPose g;
  std::vector<Pose> poses;
  for (int f = 0; f < 64; ++f) poses.push_back(pose_for(f));
  int f = 0;
  for (auto _ : state) {
    skinner.skin(poses[f++ & 63], out, g);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["vertices"] = static_cast<double>(out.rows());
}

void BM_FullSkinning(benchmark::State& state) {
  run_skinning(state, Skinner(body()));
}

void BM_SitesOnlySkinning(benchmark::State& state) {
  std::vector<int> ids;
  for (const auto& [name, v] : body().sites) ids.push_back(v);
  run_skinning(state, SubsetSkinner(body(), ids));
}

BENCHMARK(BM_RigidTransformBaseline)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FullSkinning)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SitesOnlySkinning)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  return imuposer::bench::run_with_summary(argc, argv, [](imuposer::bench::Results& r) {
    const double base = r["BM_RigidTransformBaseline"].real_time, full = r["BM_FullSkinning"].real_time,
                 sites = r["BM_SitesOnlySkinning"].real_time;  // µs
    std::printf("\nsummary (one core, %d-vertex default body)\n", body().vertex_count());
    std::printf("  full skinning      %8.1f us/frame  = %.2f x rigid baseline (%.1f us)   target <= 200 us: %s\n", full,
                full / base, base, full <= 200 ? "met" : "MISSED");
    std::printf("  sites-only (6)     %8.2f us/frame  = %.4f x full skinning                target <= 5 us: %s\n",
                sites, sites / full, sites <= 5 ? "met" : "MISSED");
  });
}
