// Tests: training: overfitting, resume, noise augmentation.
#include "imuposer/model/training.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "imuposer/imu/training_data.h"
#include "imuposer/model/pose_model.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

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
  fs::create_directories(dir / "motions" / "a");
  fs::create_directories(dir / "motions" / "b");
  write_amass_motion(test::walking_motion(300, 60, 0.0), (dir / "motions" / "a" / "clip.npz").string());
  write_amass_motion(test::walking_motion(200, 60, 1.0), (dir / "motions" / "b" / "clip.npz").string());
  SynthOptions so;
  so.motions_dir = (dir / "motions").string();
  so.out_dir = (dir / "shards").string();
  so.val_subjects = {"b"};
  synthesize_dataset(test::default_body(), so);
  auto options = [&](const std::string& name, bool noise, int epochs) {
    TrainOptions o;
    o.shards_dir = so.out_dir;
    o.out = (dir / name).string();
    o.architecture = {16, 2, 0.0};
    o.batch_size = 4;
    o.max_epochs = epochs;
    o.threads = 1;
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

}  // namespace
}  // namespace imuposer
