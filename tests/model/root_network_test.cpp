// The root-motion network (issue 31): the model file round trip with and without it, the one-frame Eigen path
// against libtorch's whole-sequence pass, and training it (train --translation) leaving the pose network's
// weights bit for bit as they were.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <random>

#include "imuposer/core/error.h"
#include "imuposer/imu/training_data.h"
#include "imuposer/model/eigen_root_network.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/model/training.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;

ModelMatrix random_input(int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, 0.5);
  ModelMatrix x(frames, kModelInputWidth);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = n(rng);
  return x;
}

TEST(RootNetwork, TheModelFileKeepsItAndModelsWithoutItStayPoseOnly) {
  const fs::path dir = test::scratch_dir();
  PoseModel plain({16, 2, 0.2}, 1);
  EXPECT_FALSE(plain.has_translation());
  EXPECT_THROW(plain.predict_root(random_input(5, 1)), InputError);
  plain.save((dir / "plain.npz").string());
  const PoseModel plain_back = PoseModel::load((dir / "plain.npz").string());
  EXPECT_FALSE(plain_back.has_translation());
  EXPECT_FALSE(nlohmann::json::parse(plain_back.metadata_json()).contains("translation"));

  PoseModel m({16, 2, 0.2}, 1);
  m.add_translation({12, 2}, 7);
  ASSERT_TRUE(m.has_translation());
  m.save((dir / "root.npz").string());
  const PoseModel back = PoseModel::load((dir / "root.npz").string());
  ASSERT_TRUE(back.has_translation());
  EXPECT_EQ(back.translation_architecture().hidden, 12);
  const nlohmann::json meta = nlohmann::json::parse(back.metadata_json());
  EXPECT_EQ(meta.at("translation").at("architecture").at("output"), kRootOutputWidth);
  EXPECT_EQ(meta.at("translation").at("weights_prefix"), "translation.");
  const ModelMatrix x = random_input(40, 2);
  const ModelMatrix a = m.predict_root(x), b = back.predict_root(x);
  ASSERT_EQ(a.rows(), 40);
  ASSERT_EQ(a.cols(), kRootOutputWidth);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ((m.predict_offline(x) - back.predict_offline(x)).cwiseAbs().maxCoeff(), 0.0f);  // the pose too
  for (Eigen::Index f = 0; f < a.rows(); ++f)  // contacts are probabilities
    for (int c = 0; c < 2; ++c) EXPECT_TRUE(a(f, c) > 0 && a(f, c) < 1);
  // Causal: a frame's output does not depend on later frames.
  const ModelMatrix head = m.predict_root(x.topRows(17));
  EXPECT_LT((head - a.topRows(17)).cwiseAbs().maxCoeff(), 1e-6f);
  // A file whose translation weights are missing is refused, naming the key.
  NpzArchive w = m.weights();
  w.erase("translation.linear2.bias");
  const std::string text = m.metadata_json();
  w["meta"] = NpyArray::from_bytes(
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
      {static_cast<std::int64_t>(text.size())});
  EXPECT_NE(test::error_of([&] { PoseModel::from_archive(w, "cut.npz"); }).find("translation.linear2.bias"),
            std::string::npos);
}

TEST(RootNetwork, TheOneFrameEigenPathEqualsLibtorch) {
  PoseModel m({16, 2, 0.2}, 3);
  m.add_translation({24, 2}, 5);
  const ModelMatrix x = random_input(200, 4);
  const ModelMatrix want = m.predict_root(x);
  EigenRootNetwork net(m);
  for (int pass = 0; pass < 2; ++pass) {  // reset() starts a sequence afresh
    for (Eigen::Index f = 0; f < x.rows(); ++f) {
      const auto got = net.step(x.row(f).data());
      for (int c = 0; c < kRootOutputWidth; ++c) ASSERT_NEAR(got[c], want(f, c), 1e-4) << f << " " << c;
    }
    net.reset();
  }
  EXPECT_THROW(EigenRootNetwork(PoseModel({16, 2, 0.2}, 3)), InputError);
}

TEST(RootNetwork, TrainingItKeepsThePoseNetworkBitForBit) {
  const fs::path dir = test::scratch_dir();
  const SynthOptions so = test::two_subject_shards(dir);
  PoseModel base({16, 2, 0.0}, 1);
  base.save((dir / "base.npz").string(), R"({"note": "the base"})");
  TrainOptions o;
  o.shards_dir = so.out_dir;
  o.out = (dir / "root.npz").string();
  o.finetune = (dir / "base.npz").string();
  o.translation = true;
  o.translation_architecture = {8, 1};
  o.batch_size = 4;
  o.max_epochs = 10;
  o.threads = 1;
  o.learning_rate = 1e-2;
  o.tempo_low = 0.8;
  o.tempo_high = 1.25;
  const TrainSummary s = train_pose_model(test::default_body(), o);
  EXPECT_EQ(s.epochs, 10);
  const PoseModel trained = PoseModel::load(o.out);
  ASSERT_TRUE(trained.has_translation());
  EXPECT_EQ(trained.translation_architecture().hidden, 8);
  const NpzArchive before = base.weights(), after = trained.weights();
  for (const auto& [name, a] : before) EXPECT_EQ(a.to_doubles(), after.at(name).to_doubles()) << name;
  const nlohmann::json meta = nlohmann::json::parse(trained.metadata_json());
  EXPECT_EQ(meta.at("note"), "the base");  // the pose model's metadata is kept
  EXPECT_EQ(meta.at("translation").at("training").at("epoch"), s.best_epoch);
  EXPECT_DOUBLE_EQ(meta.at("translation").at("labels").at("contact_speed_m_s").get<double>(), 0.4);
  // The walking motion moves 1 m/s forward: the network learns a forward velocity (well above zero).
  const ModelMatrix x =
      model_input(synthesize_imus(test::default_body(), resample(test::walking_motion(300, 60, 0.0), 25), 25),
                  parse_location_set("lw_rp_h"));
  const ModelMatrix r = trained.predict_root(x);
  EXPECT_GT(r.col(4).mean(), 0.3f);
  // Without --finetune there is no pose model to add it to.
  TrainOptions bad = o;
  bad.finetune.clear();
  bad.out = (dir / "bad.npz").string();
  EXPECT_NE(test::error_of([&] { train_pose_model(test::default_body(), bad); }).find("--finetune"), std::string::npos);
}

}  // namespace
}  // namespace imuposer
