// One method's predictions as files, beside the test motions they predict (issue 29): what another tool
// (the official IMUPoser code, TransPose/PIP, MobilePoser, a new model) wrote, scored by the same metrics
// as this project's own network.
//   DIR/SEQ/LABEL.EXT
//   SEQ    the motion's path below the motions folder without ".npz" (motions/s_01/01.npz → s_01/01)
//   LABEL  one of the 24 combination names (lw_rp_h, …), or any other name [A-Za-z0-9_.-]+ for another sensor
//          set (e.g. "6imu": TransPose's six IMUs): scored as its own row, never in the groups or device means
//   EXT    .npz (`imuposer predict` output: AMASS schema, its own frame rate), or .npy / .pt (np.save /
//          torch.save of one array: (N, 72) or (N, 24, 3) axis-angle, (N, 24, 3, 3) or (N, 216) rotation
//          matrices, row-major; local SMPL joint rotations, the root's global) at `fps` (default 25)
// Every file is resampled to 25 Hz (slerp) and must then have the truth's 25 Hz frame count; when the two
// rates differ, resampling's rounding may leave one frame more or fewer, which is trimmed or held.
// The truth is framed as this project frames it for its own models: turned to face +Z at frame 0
// (HeadingMode::calibrated, what `predict --motion` outputs for the shipped model), or as recorded.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/motion/heading.h"
#include "imuposer/motion/motion.h"
#include "imuposer/scoring/results.h"

namespace imuposer {

// The file of SEQ × LABEL in `dir` ("" when there is none); InputError when more than one extension
// exists for it (which one is meant is unclear).
std::string prediction_path(const std::string& dir, const std::string& seq, const std::string& label);

// The labels of DIR/SEQ/ that are not combination names (other sensor sets), sorted; a file whose name is
// neither a combination nor a plain label is an InputError naming it.
std::vector<std::string> other_prediction_labels(const std::string& dir, const std::string& seq);

// The prediction at `path` at 25 Hz, `truth_frames` long. `fps`: the rate of a .npy/.pt file (a .npz
// carries its own). InputError naming the file and what is wrong: another frame count, NaN or infinite
// values, a matrix that is not a rotation, an implausible axis-angle, a layout outside the four.
Motion read_prediction_at_model_rate(const std::string& path, double fps, long truth_frames);

struct PredictionEvalOptions {
  std::string motions_dir, predictions_dir;
  double prediction_fps = 25;  // of .npy/.pt files
  HeadingMode truth_heading = HeadingMode::calibrated;
  std::vector<LocationSet> combinations = supported_combinations();
};

// Scores every file of the folder against its motion: results for the combinations with at least one file
// (other sets in `other_sets`), `missing` the "SEQ/COMBO" without one (motion, then combination order).
// InputError naming the folder when it holds no prediction for any motion and combination, and naming a
// file that is bad (see above).
EvalResults evaluate_predictions(const BodyModel& body, const PredictionEvalOptions& options,
                                          const std::function<void(int, int)>& progress = {});

// `pose` as the prediction of every frame of every motion below `motions_dir` and every combination, scored
// as evaluate_predictions scores files (the mean-pose baseline: mean_pose.h).
EvalResults evaluate_constant_pose(const BodyModel& body, const Pose& pose, const std::string& motions_dir,
                                   HeadingMode truth_heading, const std::vector<LocationSet>& combinations,
                                   const std::function<void(int, int)>& progress = {});

}  // namespace imuposer
