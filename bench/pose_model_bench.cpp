// Online per-frame latency of the pose model (batch 1, exact window semantics: each frame is the last
// of the network run on the 125 frames ending there), for the paper's H = 512 and the shipped model's
// H: the Eigen path (eigen_pose_network.h) beside libtorch's own forward of the full window, in the
// same run. Targets on 2 cores: ≤ 20 ms/frame at H = 512, ≤ 5 ms/frame for the shipped model. Also
// the Eigen path on a stream (the window slid by one frame per step, as the live mode and online
// evaluation run it) with its SlidingWindowCache, and with fp16 recurrent weights too (live --fp16),
// against the same path without either. Root motion (issue 31): one live tick's root-motion step
// (eigen_root_network.h + RootTracker, the shipped model's, or a fresh one of the shipped size) beside the
// pose frame of the same H: pose + root within the shipped model's 5 ms.
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "imuposer/body/body_model_io.h"
#include "imuposer/model/eigen_pose_network.h"
#include "imuposer/model/eigen_root_network.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/scoring/root_motion.h"
#include "summary_reporter.h"

namespace {

using namespace imuposer;

int shipped_hidden() {
  try {
    return PoseModel::load_default().architecture().hidden;
  } catch (const std::exception&) {
    return 128;  // no shipped model in this build: the size it would have
  }
}

const ModelMatrix& window() {
  static const ModelMatrix w = [] {
    std::srand(1);
    return ModelMatrix(ModelMatrix::Random(kModelWindowFrames, kModelInputWidth));
  }();
  return w;
}

// A stream to slide windows over: step k's window ends at frame 125 + k (mod 1000; one wrap in 1000
// steps misses the cache).
const ModelMatrix& stream() {
  static const ModelMatrix s = [] {
    std::srand(2);
    return ModelMatrix(ModelMatrix::Random(kModelWindowFrames + 1000, kModelInputWidth));
  }();
  return s;
}

struct Models {
  std::unique_ptr<PoseModel> torch;
  std::unique_ptr<EigenPoseNetwork> eigen, half;  // half: fp16 recurrent weights
};
Models& models(int hidden) {
  static std::map<int, Models> cache;
  Models& m = cache[hidden];
  if (!m.torch) {
    m.torch = std::make_unique<PoseModel>(ModelArchitecture{hidden, 2, 0.2}, 0);
    m.eigen = std::make_unique<EigenPoseNetwork>(*m.torch);
    m.half = std::make_unique<EigenPoseNetwork>(*m.torch, "", 2, EigenPoseNetwork::Recurrent::fp16);
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const int shipped = shipped_hidden();
  // H = 256 beside the shipped size and the paper's 512: the sizes issue 13 compares.
  std::vector<int> sizes = {512, 256};
  if (shipped != 256 && shipped != 512) sizes.push_back(shipped);
  for (const int h : sizes) {
    benchmark::RegisterBenchmark(("LibtorchWindow_H" + std::to_string(h)).c_str(),
                                 [h](benchmark::State& state) {
                                   Models& m = models(h);
                                   for (auto _ : state) benchmark::DoNotOptimize(m.torch->predict_offline(window()));
                                 })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("EigenOnlineFrame_H" + std::to_string(h)).c_str(),
                                 [h](benchmark::State& state) {
                                   Models& m = models(h);
                                   for (auto _ : state) benchmark::DoNotOptimize(m.eigen->last_frame(window()));
                                 })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    for (const char* variant : {"EigenSliding_H", "EigenSlidingCached_H", "EigenSlidingCachedFp16_H"})
      benchmark::RegisterBenchmark(
          (variant + std::to_string(h)).c_str(),
          [h, variant](benchmark::State& state) {
            Models& m = models(h);
            const std::string v = variant;
            const bool cached = v != "EigenSliding_H";
            const EigenPoseNetwork& net = v == "EigenSlidingCachedFp16_H" ? *m.half : *m.eigen;
            SlidingWindowCache cache;
            long k = 0;
            for (auto _ : state)
              benchmark::DoNotOptimize(
                  net.last_frame(stream().middleRows(k++ % 1000, kModelWindowFrames), cached ? &cache : nullptr));
          })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  }
  benchmark::RegisterBenchmark("RootStep",
                               [](benchmark::State& state) {
                                 PoseModel m = [] {
                                   try {
                                     PoseModel d = PoseModel::load_default();
                                     if (d.has_translation()) return d;
                                   } catch (const std::exception&) {
                                   }
                                   PoseModel fresh(ModelArchitecture{128, 2, 0.2}, 0);
                                   fresh.add_translation({}, 0);
                                   return fresh;
                                 }();
                                 EigenRootNetwork net(m);
                                 const BodyModel body = load_default_body();
                                 RootTracker tracker(body);
                                 const Pose pose = identity_pose(24);
                                 long k = 0;
                                 for (auto _ : state) {
                                   const auto out = net.step(stream().row(k++ % 1000).data());
                                   benchmark::DoNotOptimize(tracker.step(pose, out.data()));
                                 }
                               })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  return imuposer::bench::run_with_summary(argc, argv, [shipped](imuposer::bench::Results& r) {
    std::printf("\nsummary (online, batch 1, one 125-frame window per frame)\n");
    // Targets: 5 ms at the shipped H = 128, 20 ms for any larger size up to the paper's 512.
    std::vector<std::pair<int, double>> targets = {{512, 20.0}, {256, 20.0}};
    if (shipped != 256 && shipped != 512) targets.emplace_back(shipped, 5.0);
    // A line whose runs were filtered out (--benchmark_filter) is left out, not scored on zeros.
    const auto ran = [&r](const std::vector<std::string>& names) {
      for (const auto& n : names)
        if (!r.count(n)) return false;
      return true;
    };
    for (const auto& [h, target] : targets) {
      const std::string H = std::to_string(h);
      if (ran({"LibtorchWindow_H" + H, "EigenOnlineFrame_H" + H})) {
        const double torch = r["LibtorchWindow_H" + H].real_time, eigen = r["EigenOnlineFrame_H" + H].real_time;
        std::printf(
            "  H = %-4d eigen %7.2f ms/frame = %.2f x libtorch's window forward (%.2f ms)   target <= %.0f ms: %s\n", h,
            eigen, eigen / torch, torch, target, eigen <= target ? "met" : "MISSED");
      }
      if (!ran({"EigenSliding_H" + H, "EigenSlidingCached_H" + H, "EigenSlidingCachedFp16_H" + H})) continue;
      const double plain = r["EigenSliding_H" + H].real_time, cached = r["EigenSlidingCached_H" + H].real_time,
                   half = r["EigenSlidingCachedFp16_H" + H].real_time;
      std::printf(
          "  H = %-4d on a stream: %.2f ms/frame with the sliding-window cache, %.2f without (%.2f x); fp16 recurrent "
          "weights too: %.2f ms (%.2f x)\n",
          h, cached, plain, cached / plain, half, half / plain);
    }
    const std::string S = std::to_string(shipped);
    if (ran({"RootStep", "EigenSlidingCached_H" + S})) {
      const double root = r["RootStep"].real_time, pose = r["EigenSlidingCached_H" + S].real_time;
      std::printf(
          "  root motion (network step + tracker): %.3f ms/frame = %.2f x the H = %d pose frame on a stream; pose + "
          "root %.2f ms, target <= 5 ms: %s\n",
          root, root / pose, shipped, pose + root, pose + root <= 5.0 ? "met" : "MISSED");
    }
  });
}
