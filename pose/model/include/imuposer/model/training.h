// Training the pose model on `imuposer synth` shards.
//
// Windows: every sequence is cut into kModelWindowFrames-frame windows (the last one shorter); each
// window gets one of the 24 location combinations, drawn afresh every time it is used (masking on the
// fly instead of storing 24 copies). Loss: MSE on the 6D rotations + MSE on forward-kinematics joint
// positions (metres, on `body`'s rest skeleton), over real frames only. Adam, lr 3e-4. Validation on
// the manifest's val split (subjects never seen in training; each window scored with a fixed
// combination), early stopping on it. A checkpoint (OUT.ckpt/: weights, optimizer, epoch, RNG state)
// is written after every epoch; `resume` continues from it exactly. The best model by validation loss
// is written to OUT (model file, pose_model.h) as training goes. Optional noise augmentation (below).
#pragma once
#include <functional>
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/imu/device_noise.h"
#include "imuposer/model/pose_model.h"

namespace imuposer {

struct TrainOptions {
  std::string shards_dir;  // `imuposer synth` output (manifest.json)
  std::string out;         // model file to write (.npz)
  ModelArchitecture architecture;
  int batch_size = 256;  // windows per step (the paper's 256)
  int max_epochs = 100;
  int patience = 10;  // stop after this many epochs without a better validation loss
  double learning_rate = 3e-4;
  unsigned long long seed = 0;
  int threads = 2;
  bool resume = false;     // continue from OUT.ckpt/
  double max_seconds = 0;  // > 0: stop (with a checkpoint) after this much training time
  // Consumer-device noise augmentation (device_noise.h): each window use draws, with its
  // combination, one of the device arrangements giving it and that arrangement's noise. Validation
  // windows get noise too, from a fixed per-window seed.
  bool noise = false;
  NoiseModel noise_model = NoiseModel::defaults();
  std::string metadata_json = "{}";  // extra metadata for the model file (training data, licence, …)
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

// Throws InputError for a missing or malformed shard folder, no training windows, or a checkpoint
// that does not match the options when resuming.
TrainSummary train_pose_model(const BodyModel& body, const TrainOptions& options,
                              const std::function<void(const TrainProgress&)>& progress = {});

}  // namespace imuposer
