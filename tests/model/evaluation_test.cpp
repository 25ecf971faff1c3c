// Tests: evaluation: noise, online scoring.
#include "imuposer/model/evaluation.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/scoring/metrics.h"
#include "imuposer/scoring/model_input.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;

TEST(Evaluation, NoiseIsSeededAndChangesTheErrors) {
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir / "test" / "s");
  write_amass_motion(test::walking_motion(240, 60, 0.3), (dir / "test" / "s" / "clip.npz").string());
  const PoseModel model({16, 2, 0.0}, 4);
  EvalOptions o;
  o.motions_dir = (dir / "test").string();
  o.combinations = {parse_location_set("lw_rp_h")};
  const EvalResults clean = evaluate_model(model, test::default_body(), o);
  o.noise = true;
  const EvalResults n1 = evaluate_model(model, test::default_body(), o),
                    n2 = evaluate_model(model, test::default_body(), o);
  o.seed = 9;
  const EvalResults n3 = evaluate_model(model, test::default_body(), o);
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
