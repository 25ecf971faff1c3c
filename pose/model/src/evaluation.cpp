#include "imuposer/model/evaluation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>

#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/model/motion_estimator.h"
#include "imuposer/motion/heading.h"

namespace imuposer {
namespace fs = std::filesystem;

std::vector<ClipEvaluation> evaluate_clips(const PoseModel& model, const BodyModel& body, const EvalOptions& o,
                                           int shard, int shards, const std::function<void(int, int)>& progress) {
  const std::vector<std::string> clips = list_motions(o.motions_dir);
  if (o.combinations.empty()) throw InputError("no location combinations to evaluate");
  if (!o.imu_dir.empty() && o.noise)
    throw InputError("noise is for virtual IMUs: recorded IMUs (--imu) carry their devices' own");
  if (!o.imu_dir.empty() && o.placement)
    throw InputError("placement is for virtual IMUs: recorded IMUs (--imu) come from where their devices were");
  if (shards < 1 || shard < 1 || shard > shards) throw InputError("bad shard");
  require_distinct(o.combinations, "evaluation");
  const MotionEstimator estimator(model, {o.online, o.refine, o.batch, o.refinement, &body});
  std::vector<ClipEvaluation> out;
  int mine = 0;
  for (std::size_t i = 0; i < clips.size(); ++i) mine += static_cast<int>(i % shards) == shard - 1;
  const int total = mine * static_cast<int>(o.combinations.size());
  int done = 0;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    if (static_cast<int>(i % shards) != shard - 1) continue;
    const std::string& clip = clips[i];
    ClipEvaluation e;
    e.index = static_cast<int>(i);
    e.clip = fs::path(clip).lexically_relative(o.motions_dir).generic_string();
    const Motion recorded = read_amass_motion(clip);
    const Motion m = estimator.frame_motion(recorded);
    if (m.frame_count() < 3) {  // too short for IMU synthesis (as in `synth`)
      e.skipped = true;
      done += static_cast<int>(o.combinations.size());
      out.push_back(std::move(e));
      continue;
    }
    const Motion truth = resample(m, kModelFps);
    // The turn frame_motion gave (0 for models that take motions as recorded).
    const double turn = facing_angle(m, 0) - facing_angle(recorded, 0);
    ImuSequence imu;
    if (o.imu_dir.empty()) {
      imu = synthesize_imus(body, m, kModelFps);
    } else {
      imu = read_recorded_imus(o.imu_dir, o.motions_dir, clip, kModelFps, truth.frame_count());
      turn_imus(imu, turn);
    }
    e.frames = truth.frame_count();
    // The truth's share of the root metrics, once for the clip's 24 combinations.
    const std::optional<RootTruth> root_truth_of_clip =
        model.has_translation() ? std::optional<RootTruth>(root_truth(body, truth)) : std::nullopt;
    for (std::size_t k = 0; k < o.combinations.size(); ++k) {
      const LocationSet& c = o.combinations[k];
      ImuSequence seen = imu;
      if (o.placement) {  // seeded per (clip, combination), apart from the noise
        std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<unsigned long long>(i) * 1009ULL + k + 0x9e3779b97f4a7c15ULL);
        apply_placement(seen, draw_placement(o.placement_model, rng));
      }
      if (o.noise) {  // seeded per (clip, combination): every shard draws what one run draws
        std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<unsigned long long>(i) * 1009ULL + k);
        apply_device_noise(seen, draw_arrangement(c, rng), o.noise_model, rng);
      }
      const Motion predicted = estimator.estimate(seen, c, clip);
      PoseErrors pe = pose_errors(body, predicted, truth);
      if (root_truth_of_clip) pe.root = root_errors(body, predicted, *root_truth_of_clip);
      pe.frame_mpjpe_cm.clear();  // per-frame series: not aggregated
      pe.frame_mpjve_cm.clear();
      e.errors.push_back(std::move(pe));
      if (progress) progress(++done, total);
    }
    out.push_back(std::move(e));
  }
  return out;
}

EvalResults aggregate_clip_evaluations(const std::vector<ClipEvaluation>& clips, const EvalOptions& o) {
  EvalResults r;
  r.online = o.online;
  r.refined = o.refine;
  r.noise = o.noise;
  r.placement = o.placement;
  r.recorded_imus = !o.imu_dir.empty();
  std::map<std::string, std::vector<PoseErrors>> per_combo;
  for (const ClipEvaluation& e : clips) {
    if (e.skipped) continue;
    ++r.sequences;
    r.frames += e.frames;
    for (std::size_t k = 0; k < o.combinations.size(); ++k) per_combo[o.combinations[k].name()].push_back(e.errors.at(k));
  }
  aggregate_results(per_combo, o.combinations, r);
  return r;
}

EvalResults evaluate_model(const PoseModel& model, const BodyModel& body, const EvalOptions& o,
                           const std::function<void(int, int)>& progress) {
  return aggregate_clip_evaluations(evaluate_clips(model, body, o, 1, 1, progress), o);
}

}  // namespace imuposer
