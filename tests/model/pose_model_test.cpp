// The pose model: input layout and masking, model files, offline vs online inference, training
// (a tiny model overfits a tiny set; resume), and the metrics on hand-made cases.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "imuposer/model/evaluation.h"
#include "imuposer/scoring/metrics.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/scoring/refinement.h"
#include "imuposer/pose/forward_kinematics.h"
#include "imuposer/pose/smpl_skeleton.h"
#include "imuposer/model/training.h"
#include "imuposer/pose/body_model_io.h"
#include "imuposer/pose/npz.h"
#include "imuposer/pose/rotation.h"
#include "imuposer/pose/training_data.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

const BodyModel& body() {
  static const BodyModel b = load_body_or_default("");
  return b;
}

Motion swing(int frames, double fps, double phase) { return test::walking_motion(frames, fps, phase); }

ModelMatrix random_input(int frames, unsigned seed) {
  std::srand(seed);
  return ModelMatrix::Random(frames, kModelInputWidth);
}

TEST(ModelInput, MaskingZeroesExactlyTheAbsentLocations) {
  const ImuSequence imu = synthesize_imus(body(), swing(60, 60, 0), kModelFps);
  const ModelMatrix all = model_input(imu, parse_location_set("lw_rw_lp_rp_h"));
  const LocationSet some = parse_location_set("lw_rp_h");
  const ModelMatrix masked = model_input(imu, some);
  ModelMatrix masked_after = all;
  mask_model_input(masked_after, some);
  EXPECT_EQ(masked, masked_after);
  for (int l = 0; l < kLocationCount; ++l) {
    const bool present = some.has(static_cast<Location>(l));
    for (const auto& [first, width] : {std::pair{3 * l, 3}, std::pair{15 + 9 * l, 9}}) {
      const auto block = masked.middleCols(first, width);
      if (present) {
        EXPECT_EQ(block, all.middleCols(first, width)) << l;
        EXPECT_GT(block.cwiseAbs().maxCoeff(), 0.0f) << l;
      } else {
        EXPECT_EQ(block.cwiseAbs().maxCoeff(), 0.0f) << l;
      }
    }
  }
  // Layout: accelerations divided by 30, orientations row-major.
  EXPECT_NEAR(all(10, 3 * 4 + 1), imu.acceleration[10][4][1] / 30.0, 1e-6);
  EXPECT_NEAR(all(10, 15 + 9 * 2 + 3 * 1 + 2), imu.orientation[10][2](1, 2), 1e-6);
}

TEST(ModelInput, ImuRoundTrip) {
  const ModelMatrix in = random_input(7, 5);
  const ImuSequence imu = imu_from_model_input(in, 30.0);
  EXPECT_EQ(imu.frame_count(), 7);
  EXPECT_DOUBLE_EQ(imu.acceleration[3][2].y(), in(3, 7) * 30.0);
  EXPECT_DOUBLE_EQ(imu.orientation[6][4](1, 2), in(6, 15 + 36 + 5));
  EXPECT_LT((model_input(imu, parse_location_set("lw_rw_lp_rp_h"), 30.0) - in).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ModelInput, BadInputIsRefused) {
  ModelMatrix wide(3, 61);
  wide.setZero();
  EXPECT_NE(error_of([&] { check_model_input(wide, "x.npz"); }).find("x.npz: IMU input has 61 values per frame, the model takes 60"), std::string::npos);
  ModelMatrix nan = ModelMatrix::Zero(4, kModelInputWidth);
  nan(2, 7) = std::nanf("");
  const PoseModel m({16, 2, 0.2}, 1);
  EXPECT_NE(error_of([&] { m.predict_offline(nan); }).find("frame 2 has a NaN or infinite IMU value"), std::string::npos);
  EXPECT_NE(error_of([&] { m.predict_online(nan); }).find("frame 2 has a NaN"), std::string::npos);
}

TEST(PoseModel, OnlineLastFrameEqualsOfflineForShortSequences) {
  const PoseModel m({16, 2, 0.2}, 3);
  for (const int frames : {1, 40, kModelWindowFrames}) {
    const ModelMatrix in = random_input(frames, frames);
    const ModelMatrix off = m.predict_offline(in), on = m.predict_online(in, 7);
    ASSERT_EQ(on.rows(), frames);
    EXPECT_LT((on.row(frames - 1) - off.row(frames - 1)).cwiseAbs().maxCoeff(), 1e-5) << frames;
  }
  // Past a window, frame t is the last frame of the network run on the 125 frames ending at t, and
  // (unlike offline) sees nothing after t.
  const ModelMatrix in = random_input(kModelWindowFrames + 10, 9);
  const ModelMatrix on = m.predict_online(in, 4), off = m.predict_offline(in);
  const int t = kModelWindowFrames + 5;
  const ModelMatrix window = m.predict_offline(in.middleRows(t + 1 - kModelWindowFrames, kModelWindowFrames));
  EXPECT_LT((on.row(t) - window.row(kModelWindowFrames - 1)).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_GT((on.row(t) - off.row(t)).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PoseModel, FileRoundTripAndBadFiles) {
  const fs::path dir = test::scratch_dir();
  const PoseModel m({16, 2, 0.2}, 5);
  EXPECT_EQ(m.parameter_count(), 60 * 16 + 16 + 2 * (4 * 16 * (16 + 16) + 8 * 16) + 2 * (4 * 16 * (32 + 16) + 8 * 16) + 32 * 144 + 144);
  const std::string path = (dir / "m.npz").string();
  m.save(path, R"({"licence": "test"})");
  const PoseModel back = PoseModel::load(path);
  const ModelMatrix in = random_input(30, 2);
  EXPECT_EQ(m.predict_offline(in), back.predict_offline(in));
  EXPECT_EQ(nlohmann::json::parse(back.metadata_json())["licence"], "test");
  EXPECT_EQ(nlohmann::json::parse(back.metadata_json())["architecture"]["hidden"], 16);
  // A weight of the wrong shape; a missing metadata key; a missing weight.
  NpzArchive a = read_npz(path);
  a["linear1.weight"] = NpyArray::from_floats(std::vector<float>(16 * 59, 0.f), {16, 59});
  write_npz((dir / "shape.npz").string(), a);
  EXPECT_NE(error_of([&] { PoseModel::load((dir / "shape.npz").string()); }).find("linear1.weight: shape (16, 59), the architecture needs (16, 60)"), std::string::npos);
  a = read_npz(path);
  nlohmann::json meta = nlohmann::json::parse(std::string(a["meta"].bytes.begin(), a["meta"].bytes.end()));
  meta.erase("acc_scale");
  const std::string text = meta.dump();
  a["meta"] = NpyArray::from_bytes(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), {static_cast<std::int64_t>(text.size())});
  write_npz((dir / "meta.npz").string(), a);
  EXPECT_NE(error_of([&] { PoseModel::load((dir / "meta.npz").string()); }).find("meta: missing key 'acc_scale'"), std::string::npos);
  a = read_npz(path);
  a.erase("rnn.weight_hh_l1_reverse");
  write_npz((dir / "weight.npz").string(), a);
  EXPECT_NE(error_of([&] { PoseModel::load((dir / "weight.npz").string()); }).find("rnn.weight_hh_l1_reverse"), std::string::npos);
  EXPECT_NE(error_of([&] { PoseModel::load((dir / "none.npz").string()); }).find("no such model file"), std::string::npos);
}

TEST(Training, TinyModelOverfitsTinySetAndResumes) {
  const fs::path dir = test::scratch_dir();
  for (const char* s : {"a", "b"}) {
    fs::create_directories(dir / "motions" / s);
    write_amass_motion(swing(300, 60, s[0] == 'a' ? 0.0 : 1.0), (dir / "motions" / s / "clip.npz").string());
  }
  SynthOptions so;
  so.motions_dir = (dir / "motions").string();
  so.out_dir = (dir / "shards").string();
  so.val_subjects = {"b"};
  synthesize_dataset(body(), so);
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
  const TrainSummary s = train_pose_model(body(), o, [&](const TrainProgress& p) {
    if (p.epoch_done) losses.push_back(p.train_loss);
  });
  ASSERT_EQ(losses.size(), 60u);
  EXPECT_LT(losses.back(), 0.2 * losses.front()) << losses.front() << " → " << losses.back();
  EXPECT_GT(s.best_epoch, 0);
  EXPECT_TRUE(fs::is_regular_file(o.out));
  // Resume: two more epochs continue from the checkpoint (epochs count on), with the same options.
  o.max_epochs = 62;
  o.resume = true;
  const TrainSummary r = train_pose_model(body(), o);
  EXPECT_EQ(r.epochs, 62);
  o.learning_rate = 1e-3;
  EXPECT_NE(error_of([&] { train_pose_model(body(), o); }).find("was written with other options"), std::string::npos);
  o.shards_dir = (dir / "nothing").string();
  EXPECT_NE(error_of([&] { train_pose_model(body(), o); }).find("no manifest.json"), std::string::npos);
}

// Noise augmentation: the same seed gives the same model; noise changes training (another model than
// without it); it is recorded in the metadata and part of the options a resume must match.
TEST(Training, NoiseAugmentationIsSeededAndRecorded) {
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir / "motions" / "a");
  fs::create_directories(dir / "motions" / "b");
  write_amass_motion(swing(300, 60, 0.0), (dir / "motions" / "a" / "clip.npz").string());
  write_amass_motion(swing(200, 60, 1.0), (dir / "motions" / "b" / "clip.npz").string());
  SynthOptions so;
  so.motions_dir = (dir / "motions").string();
  so.out_dir = (dir / "shards").string();
  so.val_subjects = {"b"};
  synthesize_dataset(body(), so);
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
    train_pose_model(body(), options(name, noise, 2));
    return PoseModel::load((dir / name).string());
  };
  const PoseModel a = train("a.npz", true), b = train("b.npz", true), clean = train("clean.npz", false);
  const ModelMatrix in = random_input(30, 2);
  EXPECT_EQ((a.predict_offline(in) - b.predict_offline(in)).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_GT((a.predict_offline(in) - clean.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-4f);
  EXPECT_TRUE(nlohmann::json::parse(a.metadata_json())["training"]["noise_augmentation"].get<bool>());
  EXPECT_FALSE(nlohmann::json::parse(clean.metadata_json())["training"]["noise_augmentation"].get<bool>());
  TrainOptions resume = options("clean.npz", true, 3);
  resume.resume = true;
  EXPECT_NE(error_of([&] { train_pose_model(body(), resume); }).find("was written with other options"), std::string::npos);
}

TEST(Evaluation, NoiseIsSeededAndChangesTheErrors) {
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir / "test" / "s");
  write_amass_motion(swing(240, 60, 0.3), (dir / "test" / "s" / "clip.npz").string());
  const PoseModel model({16, 2, 0.0}, 4);
  EvalOptions o;
  o.motions_dir = (dir / "test").string();
  o.combinations = {parse_location_set("lw_rp_h")};
  const EvalResults clean = evaluate_model(model, body(), o);
  o.noise = true;
  const EvalResults n1 = evaluate_model(model, body(), o), n2 = evaluate_model(model, body(), o);
  o.seed = 9;
  const EvalResults n3 = evaluate_model(model, body(), o);
  const auto mpjve = [](const EvalResults& r) { return r.combinations.at("lw_rp_h").mpjve_cm; };
  EXPECT_EQ(mpjve(n1), mpjve(n2));
  EXPECT_NE(mpjve(n1), mpjve(clean));
  EXPECT_NE(mpjve(n1), mpjve(n3));
  EXPECT_TRUE(nlohmann::json::parse(results_json(n1))["noise"].get<bool>());
  EXPECT_FALSE(nlohmann::json::parse(results_json(clean))["noise"].get<bool>());
}

// Online evaluation (run by the Eigen path) scores what PoseModel::predict_online predicts.
TEST(Evaluation, OnlineScoresTheRollingWindowPredictions) {
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir / "test" / "s");
  const Motion m = swing(400, 60, 0.2);  // 167 frames at 25 Hz: full and shorter windows
  write_amass_motion(m, (dir / "test" / "s" / "clip.npz").string());
  const PoseModel model({16, 2, 0.0}, 8);
  EvalOptions o;
  o.motions_dir = (dir / "test").string();
  o.combinations = {parse_location_set("rw_lp")};
  o.online = true;
  const PoseErrors got = evaluate_model(model, body(), o).combinations.at("rw_lp");
  const ImuSequence imu = synthesize_imus(body(), read_amass_motion((dir / "test" / "s" / "clip.npz").string()), kModelFps);
  Motion pred;
  pred.fps = kModelFps;
  pred.frames = poses_from_model_output(model.predict_online(model_input(imu, o.combinations[0], model.acc_scale())));
  const PoseErrors want = pose_errors(body(), pred, resample(read_amass_motion((dir / "test" / "s" / "clip.npz").string()), kModelFps));
  EXPECT_NEAR(got.mpjve_cm, want.mpjve_cm, 1e-3);
  EXPECT_NEAR(got.mpjre_deg, want.mpjre_deg, 1e-2);
  EXPECT_NEAR(got.jitter, want.jitter, 1e-2 * std::max(1.0, want.jitter));
}

TEST(Refinement, TurnsTheChainTowardsTheImuOrientation) {
  const Motion truth = swing(30, 25, 0.0);
  const ImuSequence imu = synthesize_imus(body(), truth, kModelFps);
  const Motion truth25 = resample(truth, kModelFps);
  // A prediction with the left elbow and the neck 25° off.
  std::vector<Pose> pred = truth25.frames;
  for (Pose& p : pred) {
    p.rotations[18] = p.rotations[18] * axis_angle_to_matrix(Eigen::Vector3d(0.44, 0, 0));
    p.rotations[12] = p.rotations[12] * axis_angle_to_matrix(Eigen::Vector3d(0, 0, 0.44));
  }
  auto site_error = [&](const std::vector<Pose>& poses, int frame, int location) {
    GlobalPose g;
    forward_kinematics(body().parents, body().rest_joints(), poses[frame], g);
    return Eigen::AngleAxisd(g.rotations[kSiteOrientationJoints[location]].transpose() * imu.orientation[frame][location]).angle();
  };
  const double before = site_error(pred, 10, 0), head_before = site_error(pred, 10, 4);
  std::vector<Pose> refined = pred;
  refine_poses(refined, imu, parse_location_set("lw_h"));
  EXPECT_NEAR(before, 0.44, 1e-6);
  EXPECT_LT(site_error(refined, 10, 0), 0.45 * before);  // 0.44 → ~0.17 rad in 10 steps
  EXPECT_LT(site_error(refined, 10, 4), 0.45 * head_before);
  // Locations without a device are left alone.
  std::vector<Pose> only_head = pred;
  refine_poses(only_head, imu, parse_location_set("h"));
  EXPECT_EQ(only_head[10].rotations[18], pred[10].rotations[18]);
  std::vector<Pose> shorter(pred.begin(), pred.end() - 1);
  EXPECT_NE(error_of([&] { refine_poses(shorter, imu, parse_location_set("h")); }).find("poses but"), std::string::npos);
}

TEST(Metrics, HandMadeCases) {
  const Motion truth = swing(20, 25, 0.3);
  PoseErrors same = pose_errors(body(), truth, truth);
  EXPECT_NEAR(same.mpjre_deg, 0, 1e-9);
  EXPECT_NEAR(same.mpjpe_cm, 0, 1e-9);
  EXPECT_NEAR(same.mpjve_cm, 0, 1e-9);
  // A translation of the whole motion is removed by root alignment.
  Motion moved = truth;
  for (Pose& p : moved.frames) p.translation += Eigen::Vector3d(0.3, -0.1, 0.2);
  EXPECT_NEAR(pose_errors(body(), moved, truth).mpjve_cm, 0, 1e-9);
  // 30° more at the left elbow: its global rotation and those of the (identity-set) wrist and hand
  // below it are 30° off, 3 of 24 joints.
  Motion bent = truth;
  for (Pose& p : bent.frames) p.rotations[18] = p.rotations[18] * axis_angle_to_matrix(Eigen::Vector3d(0, 30 * std::numbers::pi / 180, 0));
  const PoseErrors e = pose_errors(body(), bent, truth);
  EXPECT_NEAR(e.mpjre_deg, 30.0 * 3 / 24, 1e-6);
  // Joint error: the wrist and hand swing by 2 sin(15°) times their distance to the elbow.
  const Vertices rest = body().rest_joints();
  const double expected = 2 * std::sin(15 * std::numbers::pi / 180) * ((rest.row(20) - rest.row(18)).norm() + (rest.row(22) - rest.row(18)).norm()) / 24 * 100;
  EXPECT_NEAR(e.mpjpe_cm, expected, 1e-6);
  EXPECT_GT(e.region_mpjpe_cm.at("arms"), e.mpjpe_cm);
  EXPECT_NEAR(e.region_mpjpe_cm.at("legs"), 0, 1e-9);
  // Ignored joints do not count: a change at the left wrist (20) scores nothing.
  Motion wrist = truth;
  for (Pose& p : wrist.frames) p.rotations[20] = axis_angle_to_matrix(Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR(pose_errors(body(), wrist, truth).mpjve_cm, 0, 1e-9);
  // Jitter: a still prediction has none.
  Motion still = truth;
  for (Pose& p : still.frames) p = truth.frames[0];
  EXPECT_NEAR(pose_errors(body(), still, truth).jitter, 0, 1e-9);
  Motion shorter = truth;
  shorter.frames.pop_back();
  EXPECT_NE(error_of([&] { pose_errors(body(), shorter, truth); }).find("prediction has 19 frames, the truth 20"), std::string::npos);
}

}  // namespace
}  // namespace imuposer
