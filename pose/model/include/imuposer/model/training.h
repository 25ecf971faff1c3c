// Training the pose model on `imuposer synth` shards.
//
// Windows: every sequence is cut into kModelWindowFrames-frame windows (training_windows); with
// `random_offsets` the training windows are cut anew every epoch from a random offset per sequence, so
// that the network sees every frame at every position in its window over the epochs. Each window gets
// one of the 24 location combinations, drawn afresh every time it is used (masking on the fly instead
// of storing 24 copies). Loss: MSE on the 6D rotations + joint_position_weight × MSE on forward-kinematics
// joint positions (metres, on `body`'s rest skeleton), over real frames only. Adam, lr 3e-4 (constant or
// cosine-scheduled). Validation on
// the manifest's val split (subjects never seen in training; each window scored with a fixed
// combination), early stopping on it. A checkpoint (OUT.ckpt/: weights, optimizer, epoch, RNG state)
// is written after every epoch; `resume` continues from it exactly. The best model by validation loss
// is written to OUT (model file, pose_model.h) as training goes. Optional noise augmentation (below).
// The model's metadata says how its input must be framed (`input_heading`): "calibrated" when the
// shards were synthesized with calibrated headings (training_data.h), else "as-recorded".
#pragma once
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/imu/device_noise.h"
#include "imuposer/imu/placement.h"
#include "imuposer/model/pose_model.h"

namespace imuposer {

enum class LearningRateSchedule { constant, cosine };
const char* schedule_name(LearningRateSchedule s);
// "constant" or "cosine"; OptionError("lr_schedule") for anything else.
LearningRateSchedule parse_schedule(const std::string& name);

struct TrainOptions {
  std::string shards_dir;  // `imuposer synth` output (manifest.json)
  std::string out;         // model file to write (.npz)
  ModelArchitecture architecture;
  int batch_size = 256;  // windows per step (the paper's 256)
  int max_epochs = 100;
  int patience = 10;  // stop after this many epochs without a better validation loss
  double learning_rate = 3e-4;
  // constant: `learning_rate` every epoch; cosine: epoch e (from 0) of max_epochs uses
  // learning_rate × ½(1 + cos(π e / max_epochs)), from learning_rate down towards 0 at the last epoch
  // (a run stopped early by patience or max_seconds ends higher on the curve).
  LearningRateSchedule lr_schedule = LearningRateSchedule::constant;
  unsigned long long seed = 0;
  int threads = 2;
  bool random_offsets = true;  // training windows cut from a random offset per sequence every epoch
  // > 0: adds this weight × the MSE of the global rotation matrices of the bones that carry a device
  // in the window (wrist, thigh, head: kSiteOrientationJoints) — the model is told to honour them.
  double device_bone_weight = 0;
  // The weight of the joint-position MSE (metres², beside the 6D MSE, whose weight is 1).
  double joint_position_weight = 1;
  // Each epoch uses each training window under this many distinct combinations (1–24): 1 draws one at
  // random per use (the default); 24 is every combination, as the official code trains. An epoch is
  // that many times longer.
  int combinations_per_window = 1;
  std::string finetune;    // not empty: start from this model file's weights and architecture (not `architecture`)
  bool resume = false;     // continue from OUT.ckpt/
  double max_seconds = 0;  // > 0: stop (with a checkpoint) after the epoch that takes the run past this many seconds, time before a resume included
  // Consumer-device noise augmentation (device_noise.h): each window use draws, with its
  // combination, one of the device arrangements giving it and that arrangement's noise. Validation
  // windows get noise too, from a fixed per-window seed.
  bool noise = false;
  NoiseModel noise_model = NoiseModel::defaults();
  // Placement augmentation (placement.h; issue 32): each window use draws where its devices sit on their
  // limbs (offsets move the accelerations by the lever arm, mounting rotations turn the orientations),
  // applied before noise; validation windows from a fixed per-window seed, as noise.
  bool placement = false;
  PlacementModel placement_model = PlacementModel::defaults();
  // Tempo augmentation (tempo.h; issue 32): each training window use plays its motion at a factor drawn
  // log-uniformly in [tempo_low, tempo_high] (accelerations × f², rotations and targets resampled);
  // 1, 1: off. Validation keeps the recorded tempo. 0 < tempo_low ≤ 1 ≤ tempo_high ≤ 4.
  double tempo_low = 1, tempo_high = 1;
  // Root motion (issue 31; pose_model.h): train the root-motion network of the `finetune` model (a fresh one of
  // `translation_architecture` when it has none) on labels from the shards' own translation (root_motion.h),
  // with the same windows, combinations and augmentations; the pose network is not trained and is written back
  // bit for bit. Loss: the contacts' binary cross-entropy + the MSE of the velocity's means over blocks of 1, 5
  // and 25 frames (m²/s²). The model file keeps the fine-tuned model's metadata; the run's record goes under
  // translation.training.
  bool translation = false;
  TranslationArchitecture translation_architecture;
  std::string metadata_json = "{}";  // extra metadata for the model file (training data, licence, …)
  // Data-parallel training (issue 30; PyTorch's c10d with Gloo): `world_size` processes, this one `rank`
  // (0 … world_size − 1), meeting at `master` (HOST:PORT, where rank 0 listens). Every rank draws the same
  // epoch (windows, order, combinations, noise) and makes each global batch of batch_size × world_size
  // windows; rank r trains on its batch_size of them; the loss of each part is normalized by the whole
  // batch's frames, so the gradients summed over the ranks are the whole batch's: world_size ranks with
  // batch B train the model one rank trains with batch world_size × B (to float rounding; with dropout 0, as
  // the ranks' dropout masks differ from one rank's). Validation is split over the ranks and summed. Rank 0
  // alone writes the model and checkpoints; --resume reads them on every rank. A rank that stops ends the
  // others with an InputError.
  int world_size = 1, rank = 0;
  std::string master;
  double rendezvous_timeout_s = 60;   // for the group to form
  double collective_timeout_s = 1800;  // for one collective (a rank alive but slow: loading, rank 0's checkpoint)
};

struct TrainProgress {
  int epoch = 0, batch = 0, batches = 0;
  double train_loss = 0, val_loss = 0, best_val_loss = 0, windows_per_second = 0;
  bool epoch_done = false;
};

struct TrainSummary {
  int epochs = 0;  // epochs completed in total (including resumed ones)
  int best_epoch = 0;
  double best_val_loss = 0;
  bool early_stopped = false;
  long train_windows = 0, val_windows = 0;
};

// Windows (first frame, length) tiling each [first, end) frame range of `sequences`: a range shorter
// than kModelWindowFrames is one short window; a longer one is cut into full windows starting at
// first + offset, with one window at `first` when offset > 0 and one ending at `end` when the tiles
// do not, so every frame is in a window. offset = 0 without `rng`, else uniform in [0, min(W, L − W + 1))
// for a range of L frames (W = kModelWindowFrames): the same rng state, the same windows.
std::vector<std::pair<long, int>> training_windows(const std::vector<std::pair<long, long>>& sequences,
                                                   std::mt19937_64* rng);

// One epoch's (window, combination index) uses for `windows` windows, `per_window` (1–24) distinct
// combinations of `combinations` each (all of them when per_window = combinations), in a shuffled
// order: the same rng state, the same uses.
std::vector<std::pair<std::size_t, int>> epoch_uses(std::size_t windows, int per_window, int combinations,
                                                    std::mt19937_64& rng);

// The learning rate of epoch `epoch` (0-based) under options.lr_schedule (above).
double scheduled_learning_rate(const TrainOptions& options, int epoch);

// Throws InputError for a missing or malformed shard folder, no training windows, or a checkpoint
// that does not match the options when resuming.
TrainSummary train_pose_model(const BodyModel& body, const TrainOptions& options,
                              const std::function<void(const TrainProgress&)>& progress = {});

}  // namespace imuposer
