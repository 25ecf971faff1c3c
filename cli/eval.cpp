// `imuposer eval --motions DIR [--imu DIR] --out results.json [--model FILE] [--combos all|lw_rp_h,...] [--online]
//                [--refine [--refine-smoothing W]] [--noise [--noise-model FILE.json]] [--placement [--placement-model
//                FILE.json]] [--seed N] [--batch N] [--body
//                FILE] [--record NAME] [--shard K/N | --merge]`
#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_lock.h"
#include "imuposer/model/evaluation.h"
#include "imuposer/model/evaluation_shards.h"
#include "imuposer/core/shard.h"
#include "imuposer/motion/heading.h"
#include "imuposer/scoring/mean_pose.h"
#include "imuposer/scoring/prediction_folder.h"
#include "progress.h"

namespace imuposer::cli {

void add_eval(CLI::App& app) {
  auto* cmd = add_command(app, "eval");
  auto o = std::make_shared<EvalOptions>();
  auto out = std::make_shared<std::string>(), model_path = std::make_shared<std::string>(),
       body_path = std::make_shared<std::string>();
  auto combos = std::make_shared<std::vector<std::string>>();
  auto record = std::make_shared<std::string>();
  cmd->add_option("--motions", o->motions_dir, "Test motions (.npz, AMASS schema) below this folder")->required();
  auto predictions = std::make_shared<PredictionEvalOptions>();
  auto heading = std::make_shared<std::string>("calibrated");
  auto* predictions_opt = cmd->add_option(
      "--predictions", predictions->predictions_dir,
      "Score another method's predictions instead of a model: DIR/SEQ/COMBO.(npz|npy|pt) per motion and "
      "combination (README, \"Your own predictions\"); other labels than the 24 names (e.g. 6imu) are their own rows");
  cmd->add_option("--pred-fps", predictions->prediction_fps, "Frame rate of the .npy/.pt predictions (resampled to 25 Hz)")
      ->default_val(25)
      ->check(finite_range(1, 1000))
      ->needs(predictions_opt);
  auto* heading_opt = cmd->add_option("--pred-heading", *heading,
                                      "How the truth is framed for --predictions and --mean-pose: calibrated (turned "
                                      "to face +Z at frame 0, as `predict --motion` outputs) or as-recorded")
                          ->default_val("calibrated")
                          ->check(CLI::IsMember({"calibrated", "as-recorded"}));
  cmd->add_option("--imu", o->imu_dir,
                  "Recorded IMUs below this folder at the motions' relative paths (`dataset import`'s imu/), "
                  "instead of virtual ones");
  cmd->add_option("--out", *out, "results.json to write")->required();
  add_model_option(*cmd, *model_path);
  cmd->add_option("--combos", *combos, "Combinations, comma-separated (default: all 24)")->delimiter(',');
  cmd->add_flag("--online", o->online, "Rolling-window inference (slower; what a live system does)");
  cmd->add_flag("--refine", o->refine, "Joint-rotation refinement towards the IMU orientations");
  cmd->add_option("--refine-smoothing", o->refinement.smoothing_weight,
                  "Refinement: weight keeping each correction near the previous frame's")
      ->default_val(o->refinement.smoothing_weight)
      ->check(finite_range(0, 1e9));
  auto noise_model = std::make_shared<std::string>();
  cmd->add_flag("--noise", o->noise, "Consumer-device noise on the synthesized IMUs (device_noise.h)");
  cmd->add_option("--noise-model", *noise_model,
                  "Noise budgets per device (JSON; default: the built-in ones); implies --noise");
  cmd->add_flag("--placement", o->placement,
                "Devices moved and turned on their limbs (placement.h's bounds, drawn per sequence and combination)");
  auto placement_model = std::make_shared<std::string>();
  cmd->add_option("--placement-model", *placement_model,
                  "Placement bounds per location (JSON, as train's); implies --placement");
  add_seed_option(*cmd, o->seed, "Seed of the noise and placement draws");
  cmd->add_option("--batch", o->batch, "Online windows per forward pass")->default_val(64)->check(CLI::Range(1, 65536));
  add_body_option(*cmd, *body_path);
  cmd->add_option("--record", *record,
                  "Also store the results in the model file's metadata under evaluation.NAME (needs --model)");
  auto mean_of = std::make_shared<std::string>();
  auto* mean_opt = cmd->add_option(
      "--mean-pose", *mean_of,
      "Score the mean-pose baseline instead of a model: the mean local joint rotations of the motions below this "
      "folder (the training set's), as one constant prediction (README, \"Your own predictions\")");
  mean_opt->excludes(predictions_opt);
  auto shard = std::make_shared<std::string>();
  auto merge = std::make_shared<bool>(false);
  auto* shard_opt =
      add_shard_option(*cmd, *shard, "score this share of the motions (index mod N = K − 1) into OUT.parts/; the shard that completes the set writes OUT, byte for byte an unsharded run's (docs/scale.md)");
  cmd->add_flag("--merge", *merge,
                                  "Write OUT from the shards in OUT.parts/ (the same flags as the shards'; fails "
                                  "naming a shard that is missing or of another run)")
                        ->excludes(shard_opt);
  for (const char* flag : {"--shard", "--merge"}) {
    predictions_opt->excludes(flag);
    mean_opt->excludes(flag);
  }
  for (const char* flag : {"--model", "--imu", "--online", "--refine", "--noise", "--noise-model", "--placement",
                           "--placement-model", "--record"}) {
    predictions_opt->excludes(flag);
    mean_opt->excludes(flag);
  }
  cmd->callback([=] {
    const bool from_files = !predictions->predictions_dir.empty(), baseline = !mean_of->empty();
    if (heading_opt->count() > 0 && !from_files && !baseline)
      throw CLI::ValidationError("--pred-heading", "goes with --predictions or --mean-pose");
    if (!record->empty() && model_path->empty())  // before the evaluation, which takes minutes
      throw CLI::ValidationError("--record", "needs --model FILE (the shipped model is built in)");
    check_output_file(*out, "--out");
    if (!combos->empty() && !(combos->size() == 1 && (*combos)[0] == "all")) {
      check_combination_names(*combos, "--combos");
      o->combinations = parse_combination_list(*combos, "--combos");
    }
    const HeadingMode heading_mode = parse_heading_mode(*heading);
    const BodyModel body = load_body_or_default(*body_path);
    const Progress progress("eval", "items");
    const auto report = [&](int done, int total) { progress(done, total, -1); };
    EvalResults r;
    if (baseline) {  // the mean-pose baseline
      r = evaluate_constant_pose(body, mean_pose(list_motions(*mean_of), heading_mode), o->motions_dir, heading_mode,
                                 o->combinations, report);
    } else if (from_files) {  // another method's files, scored as a model's predictions are
      predictions->motions_dir = o->motions_dir;
      predictions->truth_heading = heading_mode;
      predictions->combinations = o->combinations;
      r = evaluate_predictions(body, *predictions, report);
    } else {
      if (!noise_model->empty()) {
        o->noise_model = NoiseModel::from_json_file(*noise_model);
        o->noise = true;
      }
      if (!placement_model->empty()) {
        o->placement_model = PlacementModel::from_json_file(*placement_model);
        o->placement = true;
      }
      const PoseModel model = PoseModel::load_or_default(*model_path);
      if (shard->empty() && !*merge) {
        r = evaluate_model(model, body, *o, report);
      } else {  // sharded (evaluation_shards.h)
        if (!record->empty()) throw CLI::ValidationError("--record", "goes with a whole run (or its --merge), not a shard");
        const std::string digest = eval_run_digest(model, body, *o, *model_path), parts = eval_parts_dir(*out);
        if (!shard->empty()) {
          int k = 0, n = 0;
          parse_shard(*shard, k, n);
          write_eval_shard(parts, digest, k, n, evaluate_clips(model, body, *o, k, n, report));
          const std::optional<EvalResults> merged = merge_eval_shards(parts, digest, *o, n);
          if (!merged) {
            std::cout << "wrote shard " << k << " of " << n << " to " << parts
                      << "; the shard that completes the set (or `eval --merge`) writes " << *out << "\n";
            return;
          }
          r = *merged;
        } else {
          r = *merge_eval_shards(parts, digest, *o);
        }
      }
    }
    write_results_json(r, *out);
    if (!record->empty()) {
      // Evals of one model may run side by side: each merges its record into the file as it is now,
      // under a lock, so none overwrites another's.
      const FileLock lock = FileLock::acquire(*model_path + ".lock");
      const PoseModel current = PoseModel::load(*model_path);
      nlohmann::ordered_json meta = nlohmann::ordered_json::parse(current.metadata_json());
      meta["evaluation"][*record] = nlohmann::ordered_json::parse(results_json(r));
      meta["evaluation"][*record]["motions"] = o->motions_dir;
      if (!o->imu_dir.empty()) meta["evaluation"][*record]["recorded_imus"] = o->imu_dir;
      current.save(*model_path, meta.dump());
    }
    std::cout << "wrote " << *out << ": " << (baseline ? "the mean pose of " + *mean_of + " on " : std::string())
              << r.sequences << " sequences, " << r.frames << " frames per combination";
    for (const auto& [n, e] : r.devices) std::cout << "; " << n << "-device MPJVE " << e.mpjve_cm << " cm";
    for (const auto& [n, e] : r.other_sets) std::cout << "; " << n << " MPJVE " << e.mpjve_cm << " cm";
    std::cout << "\npelvis heading error:";
    for (const auto& [n, e] : r.devices) std::cout << " " << n << "-device " << std::lround(e.pelvis_yaw_deg) << "°";
    std::cout << "\ndevice bone rotation error, with / without the device:";
    auto degrees = [](double v) { return std::isfinite(v) ? std::to_string(std::lround(v)) + "°" : std::string("-"); };
    for (const char* l : kLocationNames) {
      const DeviceUse& u = r.device_use.at(l);
      std::cout << " " << l << " " << degrees(u.bone_rotation_deg_present) << " / "
                << degrees(u.bone_rotation_deg_absent);
    }
    std::cout << "\n";
    if (!r.missing.empty())
      std::cout << "missing: " << r.missing.size() << " predictions (listed in " << *out << " under \"missing\"), "
                << "first " << r.missing.front() << "\n";
  });
}

}  // namespace imuposer::cli
