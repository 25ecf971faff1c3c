// Evaluation of a pose model the way the paper reports it: test motions → virtual IMUs (as `synth`
// makes them, 25 Hz, no augmentation) → for each location combination, the model's prediction →
// metrics.h against the motion resampled to 25 Hz; optionally with consumer-device noise. Results per combination, per
// the 12 left/right-agnostic groups, and as 1-, 2- and 3-device means.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "imuposer/imu/device_model.h"
#include "imuposer/imu/device_noise.h"
#include "imuposer/imu/placement.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/scoring/refinement.h"
#include "imuposer/scoring/results.h"

namespace imuposer {

struct EvalOptions {
  std::string motions_dir;  // AMASS-schema .npz below it (sorted)
  // Recorded IMUs instead of virtual ones: the IMU file (imu/imu_file.h) at each motion's path relative
  // to motions_dir, below this folder (`dataset import` writes imu/ beside motions/). Both are turned
  // by the same heading when the model is calibrated; lengths must agree at 25 Hz. Empty: synthesized.
  std::string imu_dir;
  std::vector<LocationSet> combinations = supported_combinations();
  bool online = false;  // rolling-window inference (pose_model.h; the Eigen path runs it where it can); else offline
  int batch = 64;       // online windows per forward
  bool refine = false;  // joint-rotation refinement (refinement.h) on the predictions
  RefineOptions refinement;
  // Consumer-device noise (device_noise.h) on the synthesized IMUs: for sequence i and combination
  // k, an arrangement giving k and its noise drawn from a generator seeded by (seed, i, k).
  bool noise = false;
  NoiseModel noise_model = NoiseModel::defaults();
  // Device placement (placement.h; issue 32) on the synthesized IMUs, before the noise: for sequence i and
  // combination k, a placement drawn from a generator seeded by (seed, i, k) apart from the noise's — how
  // a model fares with devices worn off their sites.
  bool placement = false;
  PlacementModel placement_model = PlacementModel::defaults();
  unsigned long long seed = 0;
};

// `progress(done, total)` after each (sequence, combination). InputError for a missing folder or no motions.
EvalResults evaluate_model(const PoseModel& model, const BodyModel& body, const EvalOptions& options,
                           const std::function<void(int, int)>& progress = {});

// One motion's share of an evaluation: what evaluate_model aggregates.
struct ClipEvaluation {
  int index = 0;      // in list_motions' order
  std::string clip;   // its path below the motions folder
  bool skipped = false;  // fewer than 3 frames: not scored
  long frames = 0;    // at 25 Hz
  std::vector<PoseErrors> errors;  // per combination, in the options' order
};

// The motions of shard `shard` of `shards` (index mod shards == shard − 1), scored. `progress` as above, over
// this shard's items.
std::vector<ClipEvaluation> evaluate_clips(const PoseModel& model, const BodyModel& body, const EvalOptions& options,
                                           int shard = 1, int shards = 1,
                                           const std::function<void(int, int)>& progress = {});

// Every clip's records (all shards, in index order) → the results evaluate_model gives.
EvalResults aggregate_clip_evaluations(const std::vector<ClipEvaluation>& clips, const EvalOptions& options);

}  // namespace imuposer
