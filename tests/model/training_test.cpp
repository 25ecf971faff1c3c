// Tests: training: overfitting, resume, noise augmentation.
#include "imuposer/model/training.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/training_data.h"
#include "imuposer/model/pose_model.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

// Options for a two-epoch run of a tiny network (H = 16) on `shards`, writing DIR/NAME.
TrainOptions tiny_run(const SynthOptions& shards, const fs::path& dir, const std::string& name) {
  TrainOptions o;
  o.shards_dir = shards.out_dir;
  o.out = (dir / name).string();
  o.architecture = {16, 2, 0.0};
  o.batch_size = 4;
  o.max_epochs = 2;
  o.threads = 1;
  return o;
}

TEST(Training, TinyModelOverfitsTinySetAndResumes) {
  const fs::path dir = test::scratch_dir();
  for (const char* s : {"a", "b"}) {
    fs::create_directories(dir / "motions" / s);
    write_amass_motion(test::walking_motion(300, 60, s[0] == 'a' ? 0.0 : 1.0),
                       (dir / "motions" / s / "clip.npz").string());
  }
  SynthOptions so;
  so.motions_dir = (dir / "motions").string();
  so.out_dir = (dir / "shards").string();
  so.val_subjects = {"b"};
  synthesize_dataset(test::default_body(), so);
  TrainOptions o;
  o.shards_dir = so.out_dir;
  o.out = (dir / "tiny.npz").string();
  o.architecture = {32, 2, 0.0};
  o.batch_size = 4;
  o.max_epochs = 60;
  o.patience = 1000;
  o.learning_rate = 3e-3;
  o.threads = 1;
  std::vector<double> losses;
  const TrainSummary s = train_pose_model(test::default_body(), o, [&](const TrainProgress& p) {
    if (p.epoch_done) losses.push_back(p.train_loss);
  });
  ASSERT_EQ(losses.size(), 60u);
  EXPECT_LT(losses.back(), 0.2 * losses.front()) << losses.front() << " → " << losses.back();
  EXPECT_GT(s.best_epoch, 0);
  EXPECT_TRUE(fs::is_regular_file(o.out));
  // Resume: two more epochs continue from the checkpoint (epochs count on), with the same options.
  o.max_epochs = 62;
  o.resume = true;
  const TrainSummary r = train_pose_model(test::default_body(), o);
  EXPECT_EQ(r.epochs, 62);
  o.learning_rate = 1e-3;
  EXPECT_NE(error_of([&] { train_pose_model(test::default_body(), o); }).find("was written with other options"),
            std::string::npos);
  o.shards_dir = (dir / "nothing").string();
  EXPECT_NE(error_of([&] { train_pose_model(test::default_body(), o); }).find("no manifest.json"), std::string::npos);
}

// Noise augmentation: the same seed gives the same model; noise changes training (another model than
// without it); it is recorded in the metadata and part of the options a resume must match.

TEST(Training, NoiseAugmentationIsSeededAndRecorded) {
  const fs::path dir = test::scratch_dir();
  const SynthOptions so = test::two_subject_shards(dir);
  auto options = [&](const std::string& name, bool noise, int epochs) {
    TrainOptions o = tiny_run(so, dir, name);
    o.max_epochs = epochs;
    o.noise = noise;
    return o;
  };
  auto train = [&](const std::string& name, bool noise) {
    train_pose_model(test::default_body(), options(name, noise, 2));
    return PoseModel::load((dir / name).string());
  };
  const PoseModel a = train("a.npz", true), b = train("b.npz", true), clean = train("clean.npz", false);
  const ModelMatrix in = test::random_model_input(30, 2);
  EXPECT_EQ((a.predict_offline(in) - b.predict_offline(in)).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_GT((a.predict_offline(in) - clean.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-4f);
  EXPECT_TRUE(nlohmann::json::parse(a.metadata_json())["training"]["noise_augmentation"].get<bool>());
  EXPECT_FALSE(nlohmann::json::parse(clean.metadata_json())["training"]["noise_augmentation"].get<bool>());
  TrainOptions resume = options("clean.npz", true, 3);
  resume.resume = true;
  EXPECT_NE(error_of([&] { train_pose_model(test::default_body(), resume); }).find("was written with other options"),
            std::string::npos);
}

// Placement and tempo augmentation (issue 32): seeded (two runs, the same weights), recorded in the
// metadata, part of the checkpoint's options, and they change what is learned.
TEST(Training, PlacementAndTempoAugmentationAreSeededAndRecorded) {
  const fs::path dir = test::scratch_dir();
  const SynthOptions so = test::two_subject_shards(dir);
  auto options = [&](const std::string& name, bool placement, double low, double high) {
    TrainOptions o = tiny_run(so, dir, name);
    o.placement = placement;
    o.tempo_low = low;
    o.tempo_high = high;
    return o;
  };
  auto train = [&](const std::string& name, bool placement, double low, double high) {
    train_pose_model(test::default_body(), options(name, placement, low, high));
    return PoseModel::load((dir / name).string());
  };
  const PoseModel a = train("a.npz", true, 0.8, 1.25), b = train("b.npz", true, 0.8, 1.25),
                  clean = train("clean.npz", false, 1, 1), placed = train("placed.npz", true, 1, 1),
                  tempo = train("tempo.npz", false, 0.8, 1.25);
  const ModelMatrix in = test::random_model_input(30, 2);
  EXPECT_EQ((a.predict_offline(in) - b.predict_offline(in)).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_GT((placed.predict_offline(in) - clean.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-4f);
  EXPECT_GT((tempo.predict_offline(in) - clean.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-4f);
  const nlohmann::json meta = nlohmann::json::parse(a.metadata_json())["training"];
  EXPECT_EQ(meta["tempo_augmentation"]["low"], 0.8);
  EXPECT_EQ(meta["tempo_augmentation"]["high"], 1.25);
  EXPECT_EQ(meta["placement_augmentation"]["lw"]["twist_deg"], 20.0);
  const nlohmann::json plain = nlohmann::json::parse(clean.metadata_json())["training"];
  EXPECT_FALSE(plain.contains("tempo_augmentation"));
  EXPECT_FALSE(plain.contains("placement_augmentation"));
  TrainOptions resume = options("clean.npz", true, 1, 1);
  resume.resume = true;
  resume.max_epochs = 3;
  EXPECT_NE(error_of([&] { train_pose_model(test::default_body(), resume); }).find("was written with other options"),
            std::string::npos);
  TrainOptions bad = options("bad.npz", false, 1.1, 1.25);
  EXPECT_THROW(train_pose_model(test::default_body(), bad), std::exception);
}

// The device-bone and joint-position loss weights change what is learned and are recorded (a negative
// one is refused naming it); fine-tuning starts from the given
// model (its architecture, not --hidden) and records it; calibrated shards make a calibrated model.
TEST(Training, DeviceBoneLossAndFineTuningAreRecordedAndCalibratedShardsMakeACalibratedModel) {
  const fs::path dir = test::scratch_dir();
  const SynthOptions so = test::two_subject_shards(dir);
  SynthOptions random = so;
  random.out_dir = (dir / "shards_random").string();
  random.heading = HeadingMode::random;
  synthesize_dataset(test::default_body(), random);
  auto options = [&](const std::string& name, double bones) {
    TrainOptions o = tiny_run(so, dir, name);
    o.device_bone_weight = bones;
    return o;
  };
  train_pose_model(test::default_body(), options("plain.npz", 0));
  train_pose_model(test::default_body(), options("bones.npz", 5));
  const PoseModel plain = PoseModel::load((dir / "plain.npz").string()),
                  bones = PoseModel::load((dir / "bones.npz").string());
  const ModelMatrix in = test::random_model_input(30, 2);
  EXPECT_GT((plain.predict_offline(in) - bones.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-4f);
  const auto meta = nlohmann::json::parse(bones.metadata_json());
  EXPECT_EQ(meta["training"]["device_bone_loss_weight"].get<double>(), 5.0);
  EXPECT_EQ(meta["training"]["joint_position_loss_weight"].get<double>(), 1.0);
  TrainOptions joints = options("joints.npz", 0);
  joints.joint_position_weight = 4;
  train_pose_model(test::default_body(), joints);
  const PoseModel jointy = PoseModel::load(joints.out);
  EXPECT_GT((plain.predict_offline(in) - jointy.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-4f);
  EXPECT_EQ(nlohmann::json::parse(jointy.metadata_json())["training"]["joint_position_loss_weight"].get<double>(), 4.0);
  joints.joint_position_weight = -1;
  EXPECT_NE(error_of([&] { train_pose_model(test::default_body(), joints); }).find("must be a weight in [0, 1e6)"),
            std::string::npos);
  EXPECT_EQ(meta["input_heading"], "calibrated");
  EXPECT_EQ(meta["training"]["headings"]["heading"], "calibrated");
  EXPECT_EQ(bones.input_heading(), HeadingMode::calibrated);
  // "random" is how shards are made, not how a model's input is framed: refused.
  EXPECT_NE(error_of([&] {
              bones.save((dir / "bad.npz").string(), R"({"input_heading": "random"})");
            }).find("input_heading must be"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "bad.npz"));

  // Fine-tuning: no epoch at a negligible rate keeps the weights; the architecture is the model's.
  TrainOptions ft = options("tuned.npz", 0);
  ft.finetune = (dir / "plain.npz").string();
  ft.architecture = {64, 2, 0.0};  // not used
  ft.learning_rate = 1e-9;
  ft.max_epochs = 1;
  ft.shards_dir = random.out_dir;
  train_pose_model(test::default_body(), ft);
  const PoseModel tuned = PoseModel::load(ft.out);
  EXPECT_EQ(tuned.architecture().hidden, 16);
  EXPECT_LT((plain.predict_offline(in) - tuned.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-5f);
  const auto tmeta = nlohmann::json::parse(tuned.metadata_json());
  EXPECT_EQ(tmeta["training"]["finetuned_from"]["file"], "plain.npz");
  EXPECT_EQ(tmeta["training"]["finetuned_from"]["training"]["epoch"].get<int>(),
            nlohmann::json::parse(plain.metadata_json())["training"]["epoch"].get<int>());
  EXPECT_EQ(tuned.input_heading(), HeadingMode::as_recorded);  // random-heading shards
  ft.finetune = (dir / "missing.npz").string();
  EXPECT_NE(error_of([&] { train_pose_model(test::default_body(), ft); }).find("missing.npz"), std::string::npos);
}

TEST(Training, WindowOffsetsAreRandomPerSequenceCoverEveryFrameAndRepeatPerSeed) {
  const std::vector<std::pair<long, long>> sequences = {{0, 100}, {100, 400}, {400, 650}, {650, 900}};
  // Without an rng: the fixed tiling (full windows from each start, one ending at each end).
  const auto fixed = training_windows(sequences, nullptr);
  const std::vector<std::pair<long, int>> expected = {{0, 100},   {100, 125}, {225, 125}, {275, 125},
                                                      {400, 125}, {525, 125}, {650, 125}, {775, 125}};
  EXPECT_EQ(fixed, expected);
  std::mt19937_64 a(7), b(7), c(8);
  const auto wa = training_windows(sequences, &a), wb = training_windows(sequences, &b),
             wc = training_windows(sequences, &c);
  EXPECT_EQ(wa, wb);  // same seed, same windows
  EXPECT_NE(wa, wc);
  EXPECT_NE(wa, fixed);
  // Every frame of every sequence is in a window; every window lies inside one sequence, full length
  // unless its sequence is shorter than a window.
  std::mt19937_64 r(1);
  for (int epoch = 0; epoch < 20; ++epoch) {
    std::vector<int> covered(900, 0);
    for (const auto& [start, len] : training_windows(sequences, &r)) {
      const auto s = std::find_if(sequences.begin(), sequences.end(),
                                  [&](const auto& q) { return start >= q.first && start < q.second; });
      ASSERT_NE(s, sequences.end());
      EXPECT_LE(start + len, s->second);
      EXPECT_EQ(len, std::min<long>(kModelWindowFrames, s->second - s->first));
      for (long f = start; f < start + len; ++f) covered[f] = 1;
    }
    EXPECT_EQ(std::count(covered.begin(), covered.end(), 1), 900) << "epoch " << epoch;
  }
}

// Several combinations per window: each window appears that many times, under distinct combinations
// (all 24 when asked for 24), in an order fixed by the rng's state.
TEST(Training, EpochUsesGiveEachWindowDistinctCombinations) {
  for (const int k : {1, 6, 24}) {
    std::mt19937_64 a(5), b(5), c(6);
    const auto uses = epoch_uses(10, k, 24, a);
    ASSERT_EQ(uses.size(), 10u * static_cast<std::size_t>(k));
    std::vector<std::set<int>> seen(10);
    for (const auto& [w, combo] : uses) {
      ASSERT_LT(w, 10u);
      ASSERT_GE(combo, 0);
      ASSERT_LT(combo, 24);
      EXPECT_TRUE(seen[w].insert(combo).second) << "window " << w << " twice under combination " << combo;
    }
    for (const auto& s : seen) EXPECT_EQ(static_cast<int>(s.size()), k);
    EXPECT_EQ(epoch_uses(10, k, 24, b), uses);
    EXPECT_NE(epoch_uses(10, k, 24, c), uses);
  }
  std::mt19937_64 r(0);
  EXPECT_THROW(epoch_uses(10, 0, 24, r), InputError);
  EXPECT_THROW(epoch_uses(10, 25, 24, r), InputError);
}

// The cosine schedule: from --lr at epoch 0, half of it halfway, falling every epoch towards 0 at
// --epochs; constant keeps --lr. Names parse both ways; another name is refused naming the option.
TEST(Training, CosineScheduleFallsFromTheRateToZeroOverTheEpochs) {
  TrainOptions o;
  o.learning_rate = 2e-4;
  o.max_epochs = 10;
  EXPECT_EQ(scheduled_learning_rate(o, 7), 2e-4);
  o.lr_schedule = LearningRateSchedule::cosine;
  EXPECT_NEAR(scheduled_learning_rate(o, 0), 2e-4, 1e-15);
  EXPECT_NEAR(scheduled_learning_rate(o, 5), 1e-4, 1e-15);
  EXPECT_NEAR(scheduled_learning_rate(o, 9), 2e-4 * 0.5 * (1 + std::cos(M_PI * 0.9)), 1e-15);
  EXPECT_LT(scheduled_learning_rate(o, 9), 0.03 * 2e-4);
  for (int e = 1; e < 10; ++e) EXPECT_LT(scheduled_learning_rate(o, e), scheduled_learning_rate(o, e - 1)) << e;
  EXPECT_EQ(scheduled_learning_rate(o, 12), 0.0);  // beyond the schedule (a resume with more epochs is refused)
  EXPECT_EQ(parse_schedule("cosine"), LearningRateSchedule::cosine);
  EXPECT_EQ(parse_schedule(schedule_name(LearningRateSchedule::constant)), LearningRateSchedule::constant);
  EXPECT_NE(error_of([] { parse_schedule("step"); }).find("'step'"), std::string::npos);
}

// A scheduled run trains another model than a constant rate from the same seed, records its schedule
// and length, and a resume under another schedule or length is refused.
TEST(Training, TheScheduleIsAppliedRecordedAndPartOfTheCheckpointOptions) {
  const fs::path dir = test::scratch_dir();
  const SynthOptions so = test::two_subject_shards(dir);
  auto options = [&](const std::string& name, LearningRateSchedule schedule) {
    TrainOptions o = tiny_run(so, dir, name);
    o.learning_rate = 3e-3;
    o.lr_schedule = schedule;
    return o;
  };
  train_pose_model(test::default_body(), options("flat.npz", LearningRateSchedule::constant));
  train_pose_model(test::default_body(), options("cos.npz", LearningRateSchedule::cosine));
  const PoseModel flat = PoseModel::load((dir / "flat.npz").string()),
                  cos = PoseModel::load((dir / "cos.npz").string());
  const ModelMatrix in = test::random_model_input(30, 2);
  EXPECT_GT((flat.predict_offline(in) - cos.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-5f);
  const auto meta = nlohmann::json::parse(cos.metadata_json())["training"];
  EXPECT_EQ(meta["learning_rate_schedule"], "cosine");
  EXPECT_EQ(meta["epochs_scheduled"], 2);
  EXPECT_EQ(nlohmann::json::parse(flat.metadata_json())["training"]["learning_rate_schedule"], "constant");
  TrainOptions resume = options("cos.npz", LearningRateSchedule::constant);
  resume.resume = true;
  EXPECT_NE(error_of([&] { train_pose_model(test::default_body(), resume); }).find("was written with other options"),
            std::string::npos);
  resume = options("cos.npz", LearningRateSchedule::cosine);
  resume.resume = true;
  resume.max_epochs = 3;
  EXPECT_NE(error_of([&] { train_pose_model(test::default_body(), resume); }).find("was written with other options"),
            std::string::npos);
}

// --max-seconds bounds the whole run: a resumed run counts the seconds its checkpoint records.
TEST(Training, MaxSecondsCountsTheTimeBeforeAResume) {
  const fs::path dir = test::scratch_dir();
  const SynthOptions so = test::two_subject_shards(dir);
  TrainOptions o = tiny_run(so, dir, "bounded.npz");
  o.max_epochs = 4;
  o.max_seconds = 1e-9;
  EXPECT_EQ(train_pose_model(test::default_body(), o).epochs, 1);
  const std::string state_file = (dir / "bounded.npz.ckpt" / "state.json").string();
  nlohmann::json state = nlohmann::json::parse(read_text_file(state_file, "state"));
  state["seconds"] = 1000.0;  // as if the first epoch had taken 1000 s
  write_text_file(state_file, state.dump());
  o.resume = true;
  o.max_seconds = 500;  // already past: one more epoch (the bound is checked after each), then stop
  EXPECT_EQ(train_pose_model(test::default_body(), o).epochs, 2);
  o.max_seconds = 1e6;
  EXPECT_EQ(train_pose_model(test::default_body(), o).epochs, 4);
}

// A cosine run stopped after its first epoch and resumed ends where the uninterrupted run does.
TEST(Training, AResumedCosineRunEqualsAnUninterruptedOne) {
  const fs::path dir = test::scratch_dir();
  const SynthOptions so = test::two_subject_shards(dir);
  auto options = [&](const std::string& name) {
    TrainOptions o = tiny_run(so, dir, name);
    o.max_epochs = 3;
    o.learning_rate = 3e-3;
    o.lr_schedule = LearningRateSchedule::cosine;
    return o;
  };
  train_pose_model(test::default_body(), options("whole.npz"));
  TrainOptions part = options("part.npz");
  part.max_seconds = 1e-9;  // stops after one epoch, with its checkpoint
  EXPECT_EQ(train_pose_model(test::default_body(), part).epochs, 1);
  part.max_seconds = 0;
  part.resume = true;
  EXPECT_EQ(train_pose_model(test::default_body(), part).epochs, 3);
  const PoseModel whole = PoseModel::load((dir / "whole.npz").string()),
                  resumed = PoseModel::load((dir / "part.npz").string());
  const ModelMatrix in = test::random_model_input(30, 2);
  EXPECT_EQ((whole.predict_offline(in) - resumed.predict_offline(in)).cwiseAbs().maxCoeff(), 0.0f);
}

}  // namespace
}  // namespace imuposer
