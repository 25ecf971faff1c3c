// Tests: evaluation: noise, online scoring.
#include "imuposer/model/evaluation.h"

#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "imuposer/core/error.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/motion/heading.h"
#include "imuposer/scoring/metrics.h"
#include "imuposer/scoring/model_input.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;

// A seeded draw on the test IMUs (noise, placement): switched on by `on`, it changes the errors, repeats
// per seed and is recorded in results.json under `key`; returns the options, on, for further checks.
EvalOptions expect_seeded_draw(const fs::path& dir, const std::function<void(EvalOptions&)>& on, const char* key) {
  fs::create_directories(dir / "test" / "s");
  write_amass_motion(test::walking_motion(240, 60, 0.3), (dir / "test" / "s" / "clip.npz").string());
  const PoseModel model({16, 2, 0.0}, 4);
  EvalOptions o;
  o.motions_dir = (dir / "test").string();
  o.combinations = {parse_location_set("lw_rp_h")};
  const EvalResults clean = evaluate_model(model, test::default_body(), o);
  on(o);
  const EvalResults n1 = evaluate_model(model, test::default_body(), o),
                    n2 = evaluate_model(model, test::default_body(), o);
  EvalOptions other = o;
  other.seed = 9;
  const EvalResults n3 = evaluate_model(model, test::default_body(), other);
  const auto mpjve = [](const EvalResults& r) { return r.combinations.at("lw_rp_h").mpjve_cm; };
  EXPECT_EQ(mpjve(n1), mpjve(n2));
  EXPECT_NE(mpjve(n1), mpjve(clean));
  EXPECT_NE(mpjve(n1), mpjve(n3));
  EXPECT_TRUE(nlohmann::json::parse(results_json(n1))[key].get<bool>());
  EXPECT_FALSE(nlohmann::json::parse(results_json(clean)).value(key, false));
  return o;
}

TEST(Evaluation, NoiseIsSeededAndChangesTheErrors) {
  expect_seeded_draw(test::scratch_dir(), [](EvalOptions& o) { o.noise = true; }, "noise");
}

// eval --placement (issue 32): devices moved on their limbs, seeded per (clip, combination); absent from
// results.json without it; refused for recorded IMUs.
TEST(Evaluation, PlacementIsSeededChangesTheErrorsAndIsRecorded) {
  const fs::path dir = test::scratch_dir();
  EvalOptions o = expect_seeded_draw(dir, [](EvalOptions& e) { e.placement = true; }, "placement");
  o.imu_dir = dir.string();
  EXPECT_NE(test::error_of([&] { evaluate_model(PoseModel({16, 2, 0.0}, 4), test::default_body(), o); })
                .find("placement is for virtual IMUs"),
            std::string::npos);
}

// eval --imu: recorded IMUs at the motions' relative paths. IMUs recorded from a motion facing 40° off
// score as the virtual ones of its calibrated framing (the IMUs are turned with it), to float rounding.
TEST(Evaluation, RecordedImusAreTurnedWithTheirMotionAndScoreAsVirtualOnes) {
  const fs::path dir = test::scratch_dir();
  for (const char* sub : {"motions/s", "imu/s", "turned/s", "short/s"}) fs::create_directories(dir / sub);
  const Motion m = rotate_heading(test::walking_motion(240, 60, 0.3), 0.7);
  write_amass_motion(m, (dir / "motions/s/clip.npz").string());
  const ImuSequence recorded = synthesize_imus(test::default_body(), m, kModelFps);
  write_imu_file(recorded, (dir / "imu/s/clip.npz").string());
  write_imu_file(synthesize_imus(test::default_body(), rotate_heading(m, 0.5), kModelFps),
                 (dir / "turned/s/clip.npz").string());
  ImuSequence cut = recorded;
  cut.acceleration.pop_back();
  cut.orientation.pop_back();
  write_imu_file(cut, (dir / "short/s/clip.npz").string());
  PoseModel({16, 2, 0.0}, 4).save((dir / "cal.npz").string(), R"({"input_heading": "calibrated"})");
  const PoseModel model = PoseModel::load((dir / "cal.npz").string());
  ASSERT_EQ(model.input_heading(), HeadingMode::calibrated);
  EvalOptions o;
  o.motions_dir = (dir / "motions").string();
  o.combinations = {parse_location_set("lw_rp_h"), parse_location_set("h")};
  const EvalResults virt = evaluate_model(model, test::default_body(), o);
  o.imu_dir = (dir / "imu").string();
  const EvalResults rec = evaluate_model(model, test::default_body(), o);
  for (const char* c : {"lw_rp_h", "h"}) {
    EXPECT_NEAR(rec.combinations.at(c).mpjve_cm, virt.combinations.at(c).mpjve_cm, 1e-3) << c;
    EXPECT_NEAR(rec.combinations.at(c).mpjre_deg, virt.combinations.at(c).mpjre_deg, 1e-3) << c;
  }
  EXPECT_EQ(rec.frames, virt.frames);
  EXPECT_TRUE(rec.recorded_imus);
  EXPECT_EQ(nlohmann::json::parse(results_json(rec))["imus"], "recorded");
  EXPECT_EQ(nlohmann::json::parse(results_json(virt))["imus"], "virtual");
  o.imu_dir = (dir / "turned").string();  // IMUs of another heading: the scores move
  EXPECT_GT(std::abs(evaluate_model(model, test::default_body(), o).combinations.at("h").mpjre_deg -
                     virt.combinations.at("h").mpjre_deg),
            0.01);
  o.imu_dir = (dir / "short").string();
  EXPECT_NE(test::error_of([&] { evaluate_model(model, test::default_body(), o); }).find("not the same recording?"),
            std::string::npos);
  o.imu_dir = (dir / "none").string();
  EXPECT_NE(test::error_of([&] {
              evaluate_model(model, test::default_body(), o);
            }).find((dir / "none/s/clip.npz").string() + ": no recorded IMUs"),
            std::string::npos);
  o.imu_dir = (dir / "imu").string();
  o.noise = true;
  EXPECT_NE(test::error_of([&] { evaluate_model(model, test::default_body(), o); }).find("noise is for virtual IMUs"),
            std::string::npos);
}

// Online evaluation (run by the Eigen path) scores what PoseModel::predict_online predicts.

TEST(Evaluation, OnlineScoresTheRollingWindowPredictions) {
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir / "test" / "s");
  const Motion m = test::walking_motion(400, 60, 0.2);  // 167 frames at 25 Hz: full and shorter windows
  write_amass_motion(m, (dir / "test" / "s" / "clip.npz").string());
  const PoseModel model({16, 2, 0.0}, 8);
  EvalOptions o;
  o.motions_dir = (dir / "test").string();
  o.combinations = {parse_location_set("rw_lp")};
  o.online = true;
  const PoseErrors got = evaluate_model(model, test::default_body(), o).combinations.at("rw_lp");
  const ImuSequence imu =
      synthesize_imus(test::default_body(), read_amass_motion((dir / "test" / "s" / "clip.npz").string()), kModelFps);
  Motion pred;
  pred.fps = kModelFps;
  pred.frames = poses_from_model_output(model.predict_online(model_input(imu, o.combinations[0], model.acc_scale())));
  const PoseErrors want = pose_errors(
      test::default_body(), pred, resample(read_amass_motion((dir / "test" / "s" / "clip.npz").string()), kModelFps));
  EXPECT_NEAR(got.mpjve_cm, want.mpjve_cm, 1e-3);
  EXPECT_NEAR(got.mpjre_deg, want.mpjre_deg, 1e-2);
  EXPECT_NEAR(got.jitter, want.jitter, 1e-2 * std::max(1.0, want.jitter));
}

}  // namespace
}  // namespace imuposer
