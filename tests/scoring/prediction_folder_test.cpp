// Other methods' predictions as a folder (prediction_folder.h): every layout and rate reads to the same
// poses, missing files are listed, bad files are one InputError naming them, other sensor sets are their own
// rows, and the shipped model's predictions written as files score exactly as `eval` scores the model.
#include "imuposer/scoring/mean_pose.h"
#include "imuposer/scoring/prediction_folder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "imuposer/core/npy.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/model/evaluation.h"
#include "imuposer/model/motion_estimator.h"
#include "imuposer/motion/heading.h"
#include "imuposer/scoring/model_input.h"
#include "test_support.h"

namespace imuposer {
namespace {
namespace fs = std::filesystem;
using test::error_of;

void save_npy(const fs::path& p, const NpyArray& a) {
  fs::create_directories(p.parent_path());
  const std::vector<std::uint8_t> b = serialize_npy(a);
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<long>(b.size()));
}

// A motion's poses as (N, 72) axis-angle or (N, 24, 3, 3) matrices.
NpyArray pose_array(const Motion& m, bool matrices) {
  std::vector<double> v;
  for (const Pose& p : m.frames)
    for (const Eigen::Matrix3d& R : p.rotations) {
      if (matrices) {
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) v.push_back(R(r, c));
      } else {
        const Eigen::Vector3d a = matrix_to_axis_angle(R);
        v.insert(v.end(), {a.x(), a.y(), a.z()});
      }
    }
  const std::int64_t n = m.frame_count();
  return matrices ? NpyArray::from_doubles(v, {n, 24, 3, 3}) : NpyArray::from_doubles(v, {n, 72});
}

double max_rotation_difference(const Motion& a, const Motion& b) {
  double d = 0;
  for (long f = 0; f < a.frame_count(); ++f)
    for (int j = 0; j < 24; ++j) d = std::max(d, (a.frames[f].rotations[j] - b.frames[f].rotations[j]).cwiseAbs().maxCoeff());
  return d;
}

TEST(PredictionFolder, EveryLayoutAndRateReadsToTheSamePoses) {
  const fs::path dir = test::scratch_dir();
  const Motion truth = test::walking_motion(50, 25, 0.3);
  save_npy(dir / "s/aa.npy", pose_array(truth, false));
  save_npy(dir / "s/mat.npy", pose_array(truth, true));
  write_amass_motion(truth, (dir / "s/own.npz").string());
  for (const char* f : {"aa.npy", "mat.npy", "own.npz"}) {
    const Motion m = read_prediction_at_model_rate((dir / "s" / f).string(), 25, 50);
    ASSERT_EQ(m.frame_count(), 50) << f;
    EXPECT_LT(max_rotation_difference(m, truth), 1e-12) << f;
  }
  // TransPose's shape and rate: rotation matrices at 60 Hz of the same motion, resampled to the truth's 25 Hz
  // (slerp of a motion that is itself smooth: within 5e-3 of the 25 Hz poses).
  const Motion at60 = resample(truth, 60);
  save_npy(dir / "s/m60.npy", NpyArray::from_doubles(pose_array(at60, true).to_doubles(), {at60.frame_count(), 216}));
  // 118 frames at 60 Hz span 1.95 s, 49 frames at 25 Hz: the one frame resampling's rounding leaves short of the
  // truth's 50 is held.
  Motion back = read_prediction_at_model_rate((dir / "s/m60.npy").string(), 60, 50);
  ASSERT_EQ(back.frame_count(), 50);
  EXPECT_EQ(back.frames[49].rotations[1], back.frames[48].rotations[1]);
  back.frames.pop_back();
  Motion first49 = truth;
  first49.frames.pop_back();
  EXPECT_LT(max_rotation_difference(back, first49), 5e-3);  // two slerp resamplings of a 6 rad/s swing: ~0.3°
  // At its declared rate a file of another length is named, with what it holds and what was expected.
  EXPECT_NE(error_of([&] { read_prediction_at_model_rate((dir / "s/m60.npy").string(), 25, 50); })
                .find("m60.npy: 118 frames at 25 Hz, but its motion has 50"),
            std::string::npos)
      << error_of([&] { read_prediction_at_model_rate((dir / "s/m60.npy").string(), 25, 50); });
}

TEST(PredictionFolder, BadFilesAreOneLineNamingTheFile) {
  const fs::path dir = test::scratch_dir();
  const Motion truth = test::walking_motion(30, 25, 0.3);
  NpyArray nan = pose_array(truth, false);
  std::vector<double> v = nan.to_doubles();
  v[7] = NAN;
  save_npy(dir / "s/nan.npy", NpyArray::from_doubles(v, {30, 72}));
  std::vector<double> m = pose_array(truth, true).to_doubles();
  m[0] = 2;  // a scaled first row: not a rotation
  save_npy(dir / "s/scaled.npy", NpyArray::from_doubles(m, {30, 24, 3, 3}));
  save_npy(dir / "s/wide.npy", NpyArray::from_doubles(std::vector<double>(30 * 75, 0.0), {30, 75}));
  const auto err = [&](const char* f) {
    return error_of([&] { read_prediction_at_model_rate((dir / "s" / f).string(), 25, 30); });
  };
  EXPECT_NE(err("nan.npy").find("nan.npy: holds NaN or infinite values"), std::string::npos) << err("nan.npy");
  EXPECT_NE(err("scaled.npy").find("scaled.npy: frame 0, joint 0: not a rotation matrix"), std::string::npos)
      << err("scaled.npy");
  EXPECT_NE(err("wide.npy").find("wide.npy: poses of shape (N, 72)"), std::string::npos) << err("wide.npy");
  // Two files for one item, and a file name that is no label.
  save_npy(dir / "s/lw.npy", pose_array(truth, false));
  write_amass_motion(truth, (dir / "s/lw.npz").string());
  EXPECT_NE(error_of([&] { prediction_path(dir.string(), "s", "lw"); }).find("two predictions of s × lw"),
            std::string::npos);
  save_npy(dir / "t/my set!.npy", pose_array(truth, false));
  EXPECT_NE(error_of([&] { other_prediction_labels(dir.string(), "t"); }).find("is neither a combination name"),
            std::string::npos);
}

// The shipped model's offline predictions of two motions, written as `predict` writes them (AMASS .npz)
// and one combination missing: scored from the files they equal `eval` of the model to 1e-9; the missing
// one is listed; a sensor-set label is its own row.
TEST(PredictionFolder, PredictFilesScoreExactlyAsTheModelAndMissingOnesAreListed) {
  const fs::path dir = test::scratch_dir();
  const PoseModel model = PoseModel::load_default();
  const MotionEstimator estimator(model, {});
  const std::vector<LocationSet> combos = {parse_location_set("lw"), parse_location_set("rp_h"),
                                           parse_location_set("lw_rp_h")};
  for (int k = 0; k < 2; ++k) {
    const std::string seq = "p" + std::to_string(k) + "/walk";
    const Motion recorded = rotate_heading(test::walking_motion(60 + 10 * k, 50, 0.4 * k), 0.7 * k);
    fs::create_directories((dir / "motions" / seq).parent_path());
    write_amass_motion(recorded, (dir / "motions" / (seq + ".npz")).string());
    const Motion framed = estimator.frame_motion(recorded);
    const ImuSequence imu = synthesize_imus(test::default_body(), framed, kModelFps);
    for (const LocationSet& c : combos) {
      if (k == 1 && c.name() == "rp_h") continue;  // missing
      fs::create_directories(dir / "pred" / seq);
      write_amass_motion(estimator.estimate(imu, c, seq), (dir / "pred" / seq / (c.name() + ".npz")).string());
    }
    if (k == 0) write_amass_motion(resample(framed, kModelFps), (dir / "pred" / seq / "6imu.npz").string());
  }
  EvalOptions eo;
  eo.motions_dir = (dir / "motions").string();
  eo.combinations = combos;
  const EvalResults want = evaluate_model(model, test::default_body(), eo);
  PredictionEvalOptions po;
  po.motions_dir = eo.motions_dir;
  po.predictions_dir = (dir / "pred").string();
  po.combinations = combos;
  const EvalResults got = evaluate_predictions(test::default_body(), po);
  ASSERT_EQ(got.missing, std::vector<std::string>{"p1/walk/rp_h"});
  for (const char* c : {"lw", "lw_rp_h"}) {
    EXPECT_NEAR(got.combinations.at(c).mpjve_cm, want.combinations.at(c).mpjve_cm, 1e-9) << c;
    EXPECT_NEAR(got.combinations.at(c).mpjpe_cm, want.combinations.at(c).mpjpe_cm, 1e-9) << c;
    EXPECT_NEAR(got.combinations.at(c).mpjre_deg, want.combinations.at(c).mpjre_deg, 1e-9) << c;
    EXPECT_NEAR(got.combinations.at(c).jitter, want.combinations.at(c).jitter, 1e-9) << c;
    EXPECT_NEAR(got.combinations.at(c).pelvis_yaw_deg, want.combinations.at(c).pelvis_yaw_deg, 1e-9) << c;
  }
  ASSERT_EQ(got.other_sets.count("6imu"), 1u);  // the truth itself: no error, and in no group
  EXPECT_LT(got.other_sets.at("6imu").mpjve_cm, 1e-9);
  EXPECT_EQ(got.groups.count("6imu"), 0u);
  EXPECT_EQ(got.sequences, 2);
  // A folder holding nothing for these motions is an error naming it.
  fs::create_directories(dir / "empty");
  po.predictions_dir = (dir / "empty").string();
  EXPECT_NE(error_of([&] { evaluate_predictions(test::default_body(), po); }).find("empty: no prediction for any motion"),
            std::string::npos);
}

// The mean-pose baseline: per joint the rotation nearest the mean matrix. Two motions whose knee bends by +θ
// and −θ average to no bend; one held rotation is its own mean; a motion scored against its own constant
// pose has no error, and the baseline scores the same for every combination.
TEST(PredictionFolder, TheMeanPoseIsTheChordalMeanAndAConstantPrediction) {
  const fs::path dir = test::scratch_dir();
  const auto held = [](double knee, double shoulder) {
    Motion m;
    m.fps = 30;
    Pose p = identity_pose(24);
    p.rotations[4] = axis_angle_to_matrix(Eigen::Vector3d(knee, 0, 0));
    p.rotations[16] = axis_angle_to_matrix(Eigen::Vector3d(0, 0, shoulder));
    m.frames.assign(40, p);
    return m;
  };
  fs::create_directories(dir / "train");
  write_amass_motion(held(0.6, 0.5), (dir / "train/a.npz").string());
  write_amass_motion(held(-0.6, 0.5), (dir / "train/b.npz").string());
  const Pose mean = mean_pose({(dir / "train/a.npz").string(), (dir / "train/b.npz").string()});
  EXPECT_LT((mean.rotations[4] - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((mean.rotations[16] - axis_angle_to_matrix(Eigen::Vector3d(0, 0, 0.5))).cwiseAbs().maxCoeff(), 1e-12);
  for (const Eigen::Matrix3d& R : mean.rotations) EXPECT_TRUE(is_rotation(R, 1e-12));
  fs::create_directories(dir / "test");
  write_amass_motion(held(0.6, 0.5), (dir / "test/a.npz").string());
  const std::vector<LocationSet> combos = {parse_location_set("lw"), parse_location_set("lw_rp_h")};
  const Pose own = mean_pose({(dir / "test/a.npz").string()});
  const EvalResults zero =
      evaluate_constant_pose(test::default_body(), own, (dir / "test").string(), HeadingMode::calibrated, combos);
  EXPECT_LT(zero.combinations.at("lw_rp_h").mpjve_cm, 1e-9);
  const EvalResults r =
      evaluate_constant_pose(test::default_body(), mean, (dir / "test").string(), HeadingMode::calibrated, combos);
  EXPECT_GT(r.combinations.at("lw").mpjve_cm, 1.0);  // the knee is off by 0.6 rad
  EXPECT_EQ(r.combinations.at("lw").mpjve_cm, r.combinations.at("lw_rp_h").mpjve_cm);
  EXPECT_EQ(r.sequences, 1);
}

}  // namespace
}  // namespace imuposer
