#include "imuposer/model/evaluation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/model/motion_estimator.h"
#include "imuposer/motion/heading.h"

namespace imuposer {
namespace fs = std::filesystem;

EvalResults evaluate_model(const PoseModel& model, const BodyModel& body, const EvalOptions& o,
                           const std::function<void(int, int)>& progress) {
  const std::vector<std::string> clips = list_motions(o.motions_dir);
  if (o.combinations.empty()) throw InputError("no location combinations to evaluate");
  if (!o.imu_dir.empty() && o.noise)
    throw InputError("noise is for virtual IMUs: recorded IMUs (--imu) carry their devices' own");
  require_distinct(o.combinations, "evaluation");
  std::map<std::string, std::vector<PoseErrors>> per_combo;
  const MotionEstimator estimator(model, {o.online, o.refine, o.batch, o.refinement});
  EvalResults r;
  r.online = o.online;
  r.refined = o.refine;
  r.noise = o.noise;
  r.recorded_imus = !o.imu_dir.empty();
  int clip_index = -1;
  const int total = static_cast<int>(clips.size() * o.combinations.size());
  int done = 0;
  for (const std::string& clip : clips) {
    ++clip_index;
    const Motion recorded = read_amass_motion(clip);
    const Motion m = estimator.frame_motion(recorded);
    if (m.frame_count() < 3) {
      done += static_cast<int>(o.combinations.size());
      continue;  // too short for IMU synthesis (as in `synth`)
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
    ++r.sequences;
    r.frames += truth.frame_count();
    for (std::size_t k = 0; k < o.combinations.size(); ++k) {
      const LocationSet& c = o.combinations[k];
      ImuSequence seen = imu;
      if (o.noise) {
        std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<unsigned long long>(clip_index) * 1009ULL + k);
        apply_device_noise(seen, draw_arrangement(c, rng), o.noise_model, rng);
      }
      per_combo[c.name()].push_back(pose_errors(body, estimator.estimate(seen, c, clip), truth));
      if (progress) progress(++done, total);
    }
  }
  aggregate_results(per_combo, o.combinations, r);
  return r;
}

}  // namespace imuposer
