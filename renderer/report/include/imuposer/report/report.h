// `imuposer report`: sequences × location combinations, each shown for 1 to 4 methods (report_method.h) →
// for each item a comparison video (comparison_video.h for one method without a difference panel, else
// methods_video.h), a thumbnail, each method's prediction and metrics; then results.json (scoring/results.h's
// schema; the first method's), the figures and tables (figures.h, a series per method), a grid of sample
// meshes, and index.html. Layout under OUT:
//   videos/SEQ/COMBO.mp4   thumbs/SEQ/COMBO.png (+ COMBO@PERMILLE.png per grid frame; with several methods
//   COMBO@PERMILLE.METHOD.png)   predictions/METHOD/KEY/COMBO.npz (25 Hz, float32; KEY: ReportSequence::key)
//   items/SEQ/COMBO.json (per-method metrics + input stamp)   results.json   with several methods:
//   results/METHOD.json and comparison.json   figures/…   index.html
// Resumable: an item whose items/…json carries the stamp of its current inputs (motion, combination,
// every method's input — model weights, the mean pose, the prediction files' bytes —, refinement, video
// options) and whose files exist is skipped; every file
// is written to a temporary name and renamed when complete, and an item's json is written last, so an
// interrupted run loses at most the items in progress; an item counts as finished only when its
// video still has the recorded size and parses with the recorded frame count. Runs sharing OUT:
// an item is claimed (items/SEQ/.COMBO.lock, flock) while rendered, so a second run leaves it to the
// first; every temporary name is unique per process; the summary files are checked and written under
// OUT/.summary.lock, so runs finishing together never interleave and the last to finish writes them
// (an earlier one that also finds every item done writes the same bytes). Sharding: item i (sequence-major order)
// belongs to shard (i mod N) + 1; the run that finds every item finished writes the summary files, which depend only on
// the item files — two shards together give exactly one unsharded run's outputs.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/core/shard.h"
#include "imuposer/figures/comparison_video.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/motion/motion.h"
#include "imuposer/report/report_method.h"

namespace imuposer {

struct ReportSequence {
  std::string name;  // [A-Za-z0-9_.-]+, unique: the folder name of its outputs
  Motion motion;     // ground truth, any rate (resampled to 25 Hz)
  // Recorded IMUs of the same recording (imu/imu_file.h; resampled to 25 Hz and turned with the motion as
  // `eval --imu` does); nullopt: virtual IMUs synthesized from the motion.
  std::optional<ImuSequence> imu;
  std::string imu_path;  // where `imu` came from (for errors)
  // Its SEQ in prediction folders (scoring/prediction_folder.h): the motion's path below its motions folder
  // without ".npz" ('/'-separated); "" = `name`.
  std::string key;
};

// Every motion below `motions_dir` (list_motions' order) as a sequence named by its path below it ('/' as
// '_', without ".npz"); with `imu_dir`, each with the recorded IMUs at the same relative path below it
// (`dataset import`'s layout). InputError naming a missing or bad file.
std::vector<ReportSequence> sequences_from_folder(const std::string& motions_dir, const std::string& imu_dir = "");

struct ReportOptions {
  std::string title = "imuposer report";
  std::string label = "report";                // the series name in the figures and table
  double thumbnail_at = 0.375;                 // the frame (fraction of each sequence) of thumbnails and the mesh grid
  std::vector<std::string> grid_combinations;  // the mesh grid's columns (default lw rp h lw_rp lw_h lw_rp_h)
  std::vector<double> grid_frames;  // the mesh grid's frames per sequence, as fractions (default: thumbnail_at)
  std::vector<ReportSequence> sequences;
  std::vector<LocationSet> combinations = supported_combinations();
  std::string model;   // model file or TorchScript module; "" = the shipped model (when `methods` is empty)
  // Up to 4 methods shown side by side and scored alike (report_method.h); empty: one, the model `model`
  // named `label` (its predictions/ folder: the label with characters outside [A-Za-z0-9_.-] as '_').
  std::vector<ReportMethod> methods;
  // A difference panel in every video: (A, B) method names, B's per-vertex error minus A's.
  std::optional<std::pair<std::string, std::string>> difference;
  bool refine = true;  // joint-rotation refinement on the predictions
  bool online =
      false;  // each frame from its 125-frame window's end, as a live system (the paper's table); else offline
  ComparisonOptions video;
  // World mode (issue 31, comparison_video.h): "world", "root", or "" — world for the one-method videos whose
  // prediction carries a root translation (a model with root motion), root-centred otherwise. Several methods
  // side by side stay root-centred.
  std::string space;
  std::string out_dir;
  int shard = 1, shards = 1;  // this run's part: 1 … shards
};

struct ReportSummary {
  int items = 0;  // in this shard
  int rendered = 0, skipped = 0;
  int busy = 0;           // claimed by another run on the same folder (left to it)
  bool complete = false;  // every item of every shard finished, summary files written
};

// `progress(done, total, frames)`: items of this shard and frames rendered so far.
ReportSummary run_report(const BodyModel& body, const ReportOptions& options,
                         const std::function<void(int, int, long)>& progress = {});

// A report spec (JSON): {"title", "label", "thumbnail_at", "grid_frames", "grid_combinations", "sequences": ["a.npz" |
// "DIR" (every motion below, sequences_from_folder) | {"name", "motion": "a.npz", "imu": "a_imu.npz" (recorded IMUs,
// optional)} | {"motions": "DIR", "imu": "DIR" (optional)} | {"name", "keyframes": "k.json"}], "combinations": "all" |
// ["lw_rp_h", …], "model", "methods": [{"name", "model": FILE ("" = shipped) | "predictions": DIR | "mean_pose": DIR,
// "fps" (predictions' .npy/.pt rate), "heading": "calibrated" | "as-recorded"}, …] (instead of "model"), "difference":
// ["A", "B"], "refine", "online", "size": "1280x720", "crf", "preset", "view", "second_row", "aa", "out"}; paths
// relative to the spec's folder. InputError naming the spec and the field for a missing file, an unknown combination or
// key, a bad name or value.
ReportOptions read_report_spec(const std::string& path, const BodyModel& body);

// InputError "WHAT 'NAME': use letters, digits, _ . - …" unless `name` is a plain file-name component
// ([A-Za-z0-9_.-]+, not "." or ".."): sequence names become folder names under OUT.
void check_sequence_name(const std::string& name, const std::string& what);

// OptionError("method") for more than 4 methods or a name given twice, OptionError("difference") for a
// difference naming a method not in the report (or one method twice): before any work.
void check_report_methods(const ReportOptions& options);

// parse_shard: core/shard.h.

}  // namespace imuposer
