// `imuposer train --data SHARDS --out MODEL.npz [--hidden H] [--batch-size B] [--epochs N]
//                 [--patience P] [--lr LR] [--lr-schedule constant|cosine] [--seed S] [--threads T] [--resume]
//                 [--max-seconds S]
//                 [--noise [--noise-model FILE.json]] [--placement [--placement-model FILE.json]] [--tempo LOW,HIGH]
//                 [--meta EXTRA.json]
//                 [--translation [--translation-hidden H]] (with --finetune: train the root-motion network only)
//                 [--body FILE]`
#include <unistd.h>

#include <optional>
#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/tempo.h"
#include "imuposer/model/training.h"

namespace imuposer::cli {

// The group from Slurm's environment when `srun` started this process as one of several tasks: SLURM_STEP_NUM_TASKS
// ranks, this one SLURM_PROCID, meeting on the step's first node (SLURM_STEP_NODELIST's first host: "n1",
// "n[1-4]", "n[1,3]", "a,b"; IMUPOSER_MASTER_ADDR instead, where node names do not resolve to the address
// the ranks should use) at IMUPOSER_MASTER_PORT or 29500 + SLURM_JOB_ID mod 1000.
void from_slurm(TrainOptions& o) {
  // srun's step variables (the batch script and `salloc` shells have SLURM_NTASKS too, but no step of N tasks).
  const char* tasks = std::getenv("SLURM_STEP_NUM_TASKS");
  const char* procid = std::getenv("SLURM_PROCID");
  const char* nodes = std::getenv("SLURM_STEP_NODELIST");
  if (!tasks || !procid || !nodes || std::atoi(tasks) < 2) return;
  o.world_size = std::atoi(tasks);
  o.rank = std::atoi(procid);
  // The first host: up to the first ',' outside brackets; "n[1-4]-ib" → "n1-ib".
  const std::string list = nodes;
  std::string first;
  for (std::size_t i = 0; i < list.size();) {
    if (list[i] == ',') break;
    if (list[i] == '[') {
      const std::size_t end = list.find(']', i), stop = list.find_first_of(",-]", i + 1);
      first += list.substr(i + 1, stop - i - 1);
      i = end == std::string::npos ? list.size() : end + 1;
      continue;
    }
    first += list[i++];
  }
  if (const char* addr = std::getenv("IMUPOSER_MASTER_ADDR"); addr && *addr) first = addr;  // a name that resolves
  const char* port = std::getenv("IMUPOSER_MASTER_PORT");
  const char* job = std::getenv("SLURM_JOB_ID");
  o.master = first + ":" + (port ? std::string(port) : std::to_string(29500 + (job ? std::atoi(job) % 1000 : 0)));
}

void add_train(CLI::App& app) {
  auto* cmd = add_command(app, "train");
  auto o = std::make_shared<TrainOptions>();
  auto body_path = std::make_shared<std::string>(), meta_path = std::make_shared<std::string>();
  cmd->add_option("--data", o->shards_dir, "Shard folder written by `imuposer synth`")->required();
  cmd->add_option("--out", o->out, "Model file to write (.npz); the checkpoint goes to OUT.ckpt/")->required();
  cmd->add_option("--hidden", o->architecture.hidden, "LSTM hidden size H (the paper's 512)")->default_val(512);
  cmd->add_option("--batch-size", o->batch_size, "Windows per step")->default_val(256);
  cmd->add_option("--epochs", o->max_epochs, "Most epochs")->default_val(100);
  cmd->add_option("--patience", o->patience, "Stop after this many epochs without a better validation loss")
      ->default_val(10);
  cmd->add_option("--lr", o->learning_rate, "Adam learning rate")->default_val(3e-4)->check(finite_range(1e-12, 10));
  auto schedule = std::make_shared<std::string>("constant");
  cmd->add_option(
         "--lr-schedule", *schedule,
         "constant, or cosine: each epoch's rate falls from --lr towards 0 at --epochs (½(1 + cos(π e / epochs)))")
      ->default_val("constant")
      ->check(CLI::IsMember({"constant", "cosine"}));
  add_seed_option(*cmd, o->seed, "Seed of initialization, shuffling, combinations and dropout");
  cmd->add_option("--threads", o->threads, "CPU threads")->default_val(2);
  cmd->add_flag("--resume", o->resume, "Continue from OUT.ckpt/ (same options)");
  auto fixed_windows = std::make_shared<bool>(false);
  cmd->add_flag("--fixed-windows", *fixed_windows,
                "Cut the training windows at the same frames every epoch (default: from a random offset per sequence)");
  cmd->add_option("--max-seconds", o->max_seconds,
                  "Stop after the epoch that brings the run's training time past this, with a checkpoint; a resumed run counts the time before (0: no limit)")
      ->default_val(0)
      ->check(finite_range(0, 1e9));
  cmd->add_option("--device-bone-loss", o->device_bone_weight,
                  "Weight of a loss on the global orientation of the bones carrying a device (0: off)")
      ->default_val(0)
      ->check(finite_range(0, 1e6));
  cmd->add_option("--joint-loss", o->joint_position_weight,
                  "Weight of the joint-position loss (forward kinematics, metres) beside the 6D rotation loss's 1")
      ->default_val(1)
      ->check(finite_range(0, 1e6));
  cmd->add_option("--combinations-per-window", o->combinations_per_window,
                  "Each epoch uses each window under this many distinct device combinations (1: one drawn per use; "
                  "24: all, as the official code; an epoch is that many times longer)")
      ->default_val(1)
      ->check(CLI::Range(1, 24));
  cmd->add_option("--finetune", o->finetune,
                  "Start from this model file's weights (its hidden size; --hidden is not used)");
  auto noise_model = std::make_shared<std::string>();
  cmd->add_flag("--noise", o->noise, "Consumer-device noise augmentation (a device arrangement per window use)");
  cmd->add_option("--noise-model", *noise_model,
                  "Noise budgets per device (JSON; default: the built-in ones); implies --noise");
  cmd->add_flag("--placement", o->placement,
                "Device-placement augmentation: each window use moves and turns its devices on their limbs within "
                "placement.h's bounds (docs/pose-model.md, \"Augmentations\")");
  auto placement_model = std::make_shared<std::string>();
  cmd->add_option("--placement-model", *placement_model,
                  "Placement bounds per location (JSON; default: the built-in ones); implies --placement");
  cmd->add_flag(
      "--translation", o->translation,
      "Train the root-motion network (foot contacts + root velocity, docs/pose-model.md \"Root motion\") of the "
      "--finetune model; its pose network is kept as it is");
  cmd->add_option("--translation-hidden", o->translation_architecture.hidden,
                  "Hidden size of a new root-motion network (one the --finetune model has keeps its own)")
      ->default_val(64)
      ->check(CLI::Range(1, 4096));
  auto tempo = std::make_shared<std::string>();
  cmd->add_option("--tempo", *tempo,
                  "LOW,HIGH: tempo augmentation, each training window use played at a factor drawn log-uniformly in "
                  "[LOW, HIGH] (e.g. 0.8,1.25; 0 < LOW <= 1 <= HIGH <= 4)");
  cmd->add_option("--dropout", o->architecture.dropout, "Dropout on the input (the paper's 0.2; 0 for runs that must "
                                                         "repeat exactly across rank counts)")
      ->default_val(0.2)
      ->check(finite_range(0, 0.95));
  auto* world_opt = cmd->add_option("--world-size", o->world_size,
                                    "Data-parallel training over this many processes (PyTorch c10d, Gloo; docs/scale.md); "
                                    "under `srun` read from SLURM_NTASKS")
                        ->check(CLI::Range(1, 4096));
  cmd->add_option("--rank", o->rank, "This process's rank, 0 … world size − 1 (under `srun`: SLURM_PROCID)")
      ->needs(world_opt);
  cmd->add_option("--master", o->master,
                  "HOST:PORT where rank 0 listens and the ranks meet (under `srun`: the job's first node, port "
                  "IMUPOSER_MASTER_PORT or 29500 + job id mod 1000)")
      ->needs(world_opt)
      ->check(parsed_by(
          [](const std::string& v) {
            const std::size_t colon = v.rfind(':');
            const std::string port = colon == std::string::npos ? "" : v.substr(colon + 1);
            if (colon == 0 || port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
                std::stoi(port) < 1 || std::stoi(port) > 65535)
              throw InputError("'" + v + "': expected HOST:PORT (port 1–65535)");
          },
          "HOST:PORT"));
  cmd->add_option("--meet-timeout", o->rendezvous_timeout_s, "Seconds for the ranks to meet at --master")
      ->default_val(60)
      ->check(finite_range(1, 86400));
  cmd->add_option("--meta", *meta_path, "JSON object merged into the model's metadata (training data, licence, ...)");
  add_body_option(*cmd, *body_path);
  cmd->callback([o, body_path, meta_path, noise_model, fixed_windows, schedule, world_opt, tempo, placement_model] {
    check_output_file(o->out, "--out", /*streams_ok=*/false);  // before hours of training
    if (world_opt->count() == 0) from_slurm(*o);  // started by `srun --ntasks N`: Slurm says who is who
    if (o->rank >= o->world_size)
      throw CLI::ValidationError("--rank", std::to_string(o->rank) + ": a rank of " + std::to_string(o->world_size) +
                                               " processes is 0 … " + std::to_string(o->world_size - 1));
    if (o->world_size > 1 && o->master.empty()) throw CLI::ValidationError("--master", "HOST:PORT is needed with --world-size above 1");
    if (o->translation && o->finetune.empty())
      throw CLI::ValidationError("--translation",
                                 "trains the root motion of a pose model: name it with --finetune MODEL.npz");
    if (!tempo->empty()) {
      const std::size_t comma = tempo->find(',');
      const std::optional<double> low = comma == std::string::npos ? std::nullopt : parse_finite(tempo->substr(0, comma)),
                                  high = comma == std::string::npos ? std::nullopt : parse_finite(tempo->substr(comma + 1));
      if (!low || !high || !valid_tempo_range(*low, *high))
        throw CLI::ValidationError("--tempo", "'" + *tempo + "': expected LOW,HIGH with 0 < LOW <= 1 <= HIGH <= 4 (e.g. 0.8,1.25)");
      o->tempo_low = *low;
      o->tempo_high = *high;
    }
    o->random_offsets = !*fixed_windows;
    o->lr_schedule = parse_schedule(*schedule);
    if (!noise_model->empty()) {
      o->noise_model = NoiseModel::from_json_file(*noise_model);
      o->noise = true;
    }
    if (!placement_model->empty()) {
      o->placement_model = PlacementModel::from_json_file(*placement_model);
      o->placement = true;
    }
    if (!meta_path->empty()) {
      o->metadata_json = read_text_file(*meta_path, "metadata (--meta)");
    }
    const BodyModel body = load_body_or_default(*body_path);
    const bool tty = ::isatty(STDERR_FILENO);
    auto progress = [tty](const TrainProgress& p) {
      if (p.epoch_done) {
        std::fprintf(stderr, "%sepoch %d: train loss %.5f, val loss %.5f (best %.5f), %.0f windows/s\n",
                     tty ? "\r\033[K" : "", p.epoch, p.train_loss, p.val_loss, p.best_val_loss, p.windows_per_second);
      } else if (tty) {
        std::fprintf(stderr, "\r\033[Kepoch %d [%d/%d] loss %.5f, %.0f windows/s", p.epoch, p.batch, p.batches,
                     p.train_loss, p.windows_per_second);
      }
    };
    const TrainSummary s = train_pose_model(body, *o, progress);
    std::cout << "trained " << s.epochs << " epochs (" << s.train_windows << " training windows, " << s.val_windows
              << " validation); best validation loss " << s.best_val_loss << " at epoch " << s.best_epoch
              << (s.early_stopped ? " (stopped early)" : "") << "; model in " << o->out << "\n";
  });
}

}  // namespace imuposer::cli
