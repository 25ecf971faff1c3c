// `imuposer synth --motions DIR --out DIR [--imu DIR] [--body FILE] [--val-fraction F | --val-subjects A,B]
// [--no-mirror] [--bodies fixed|proportions|shapes]
//                 [--heading calibrated|random|as-recorded] [--heading-error DEG] [--seed N] [--shard-frames N]
//                 [--shard K/N | --merge]`
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/shard.h"
#include "imuposer/imu/training_data.h"
#include "progress.h"

namespace imuposer::cli {

void add_synth(CLI::App& app) {
  auto* cmd = add_command(app, "synth");
  auto o = std::make_shared<SynthOptions>();
  auto body_path = std::make_shared<std::string>();
  auto no_mirror = std::make_shared<bool>(false), no_heading = std::make_shared<bool>(false);
  auto heading = std::make_shared<std::string>("calibrated");
  cmd->add_option("--motions", o->motions_dir, "Folder of motions (.npz, AMASS schema; subject = parent folder)")
      ->required();
  cmd->add_option("--out", o->out_dir, "Output folder for shards and manifest.json")->required();
  add_body_option(*cmd, *body_path);
  cmd->add_option("--imu", o->imu_dir,
                  "Recorded IMUs (`dataset import` output: the same layout as --motions) instead of virtual ones, "
                  "to fine-tune on real devices; no mirrored copies");
  cmd->add_option("--val-fraction", o->val_fraction, "Share of subjects held out for validation")->default_val(0.1);
  cmd->add_option("--val-subjects", o->val_subjects,
                  "Exactly these subjects (folder names) for validation, comma-separated")
      ->delimiter(',');
  cmd->add_flag("--no-mirror", *no_mirror, "Do not add left-right mirrored copies");
  auto* heading_option =
      cmd->add_option("--heading", *heading,
                      "Turn of each sequence about the vertical: calibrated (face +Z at its first frame, as a "
                      "calibration does, then a random error within --heading-error), random, or as-recorded")
          ->default_val("calibrated");
  cmd->add_option("--heading-error", o->heading_error_deg,
                  "Calibrated headings: uniform calibration error bound (degrees)")
      ->default_val(10);
  cmd->add_flag("--no-random-heading", *no_heading, "Same as --heading as-recorded (older spelling)")
      ->excludes(heading_option);
  auto bodies = std::make_shared<std::string>("fixed");
  cmd->add_option("--bodies", *bodies,
                  "Body of each virtual sequence: fixed (the --body as given), proportions (its segment lengths "
                  "and girth drawn per sequence) or shapes (betas drawn per sequence: SMPL or MakeHuman bodies); "
                  "body_family.h gives the ranges")
      ->default_val("fixed")
      ->check(CLI::IsMember({"fixed", "proportions", "shapes"}));
  add_seed_option(*cmd, o->seed, "Seed of the split, the headings and the bodies");
  cmd->add_option("--shard-frames", o->shard_frames, "Frames per shard before it is written")->default_val(100000);
  auto shard = std::make_shared<std::string>();
  auto* shard_opt =
      add_shard_option(*cmd, *shard, "make this share of the clips (index mod N = K − 1) into OUT/.synth-parts/; the shard that completes the set writes the dataset, byte for byte an unsharded run's (docs/scale.md)");
  cmd->add_flag("--merge", o->merge, "Write the dataset from the shards' parts (the same flags as the shards')")
      ->excludes(shard_opt);
  cmd->callback([o, body_path, no_mirror, no_heading, heading, shard, bodies] {
    o->mirror = !*no_mirror;
    o->bodies = parse_body_family(*bodies);
    if (o->bodies != BodyFamily::fixed && !o->imu_dir.empty())
      throw CLI::ValidationError("--bodies", "recorded IMUs (--imu) come from their wearer's body; --bodies is for virtual ones");
    if (!shard->empty()) parse_shard(*shard, o->shard, o->shards);
    o->heading = *no_heading ? HeadingMode::as_recorded : parse_heading_mode(*heading);
    const BodyModel body = load_body_or_default(*body_path);
    const Progress progress("synth", "clips");
    const SynthSummary s = synthesize_dataset(body, *o, progress);
    if (!s.complete) {
      std::cout << "wrote shard " << o->shard << " of " << o->shards << " to " << o->out_dir
                << "/.synth-parts; the shard that completes the set (or `synth --merge`) writes the dataset\n";
      return;
    }
    std::cout << "wrote " << s.shards << " shards to " << o->out_dir << ": " << s.clips << " clips, " << s.sequences
              << " sequences, " << s.frames << " frames at 25 Hz; train subjects " << s.train_subjects.size()
              << ", val " << s.val_subjects.size() << "\n";
    if (!s.skipped.empty())
      std::cerr << "synth: skipped " << s.skipped.size()
                << " clip(s) with fewer than 3 frames (listed in manifest.json), e.g. " << s.skipped[0] << "\n";
  });
}

}  // namespace imuposer::cli
