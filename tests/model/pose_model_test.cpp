// Tests: the pose model: online vs offline, model files.
#include "imuposer/model/pose_model.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "imuposer/core/npz.h"
#include "imuposer/scoring/model_input.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

TEST(PoseModel, OnlineLastFrameEqualsOfflineForShortSequences) {
  const PoseModel m({16, 2, 0.2}, 3);
  for (const int frames : {1, 40, kModelWindowFrames}) {
    const ModelMatrix in = test::random_model_input(frames, frames);
    const ModelMatrix off = m.predict_offline(in), on = m.predict_online(in, 7);
    ASSERT_EQ(on.rows(), frames);
    EXPECT_LT((on.row(frames - 1) - off.row(frames - 1)).cwiseAbs().maxCoeff(), 1e-5) << frames;
  }
  // Past a window, frame t is the last frame of the network run on the 125 frames ending at t, and
  // (unlike offline) sees nothing after t.
  const ModelMatrix in = test::random_model_input(kModelWindowFrames + 10, 9);
  const ModelMatrix on = m.predict_online(in, 4), off = m.predict_offline(in);
  const int t = kModelWindowFrames + 5;
  const ModelMatrix window = m.predict_offline(in.middleRows(t + 1 - kModelWindowFrames, kModelWindowFrames));
  EXPECT_LT((on.row(t) - window.row(kModelWindowFrames - 1)).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_GT((on.row(t) - off.row(t)).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PoseModel, FileRoundTripAndBadFiles) {
  const fs::path dir = test::scratch_dir();
  const PoseModel m({16, 2, 0.2}, 5);
  EXPECT_EQ(m.parameter_count(),
            60 * 16 + 16 + 2 * (4 * 16 * (16 + 16) + 8 * 16) + 2 * (4 * 16 * (32 + 16) + 8 * 16) + 32 * 144 + 144);
  const std::string path = (dir / "m.npz").string();
  m.save(path, R"({"licence": "test"})");
  const PoseModel back = PoseModel::load(path);
  const ModelMatrix in = test::random_model_input(30, 2);
  EXPECT_EQ(m.predict_offline(in), back.predict_offline(in));
  EXPECT_EQ(nlohmann::json::parse(back.metadata_json())["licence"], "test");
  EXPECT_EQ(nlohmann::json::parse(back.metadata_json())["architecture"]["hidden"], 16);
  // A weight of the wrong shape; a missing metadata key; a missing weight.
  NpzArchive a = read_npz(path);
  a["linear1.weight"] = NpyArray::from_floats(std::vector<float>(16 * 59, 0.f), {16, 59});
  write_npz((dir / "shape.npz").string(), a);
  EXPECT_NE(error_of([&] {
              PoseModel::load((dir / "shape.npz").string());
            }).find("linear1.weight: shape (16, 59), the architecture needs (16, 60)"),
            std::string::npos);
  a = read_npz(path);
  nlohmann::json meta = nlohmann::json::parse(std::string(a["meta"].bytes.begin(), a["meta"].bytes.end()));
  meta.erase("acc_scale");
  const std::string text = meta.dump();
  a["meta"] = NpyArray::from_bytes(
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
      {static_cast<std::int64_t>(text.size())});
  write_npz((dir / "meta.npz").string(), a);
  EXPECT_NE(error_of([&] { PoseModel::load((dir / "meta.npz").string()); }).find("meta: missing key 'acc_scale'"),
            std::string::npos);
  a = read_npz(path);
  a.erase("rnn.weight_hh_l1_reverse");
  write_npz((dir / "weight.npz").string(), a);
  EXPECT_NE(error_of([&] { PoseModel::load((dir / "weight.npz").string()); }).find("rnn.weight_hh_l1_reverse"),
            std::string::npos);
  EXPECT_NE(error_of([&] { PoseModel::load((dir / "none.npz").string()); }).find("no such model file"),
            std::string::npos);
}

TEST(PoseModel, NonFiniteInputIsRefused) {
  ModelMatrix nan = ModelMatrix::Zero(4, kModelInputWidth);
  nan(2, 7) = std::nanf("");
  const PoseModel m({16, 2, 0.2}, 1);
  EXPECT_NE(error_of([&] { m.predict_offline(nan); }).find("frame 2 has a NaN or infinite IMU value"),
            std::string::npos);
  EXPECT_NE(error_of([&] { m.predict_online(nan); }).find("frame 2 has a NaN"), std::string::npos);
}

}  // namespace
}  // namespace imuposer
