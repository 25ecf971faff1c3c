// Helpers shared by the tests: the open-data folder, scratch folders, and tiny hand-made bodies.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/image.h"
#include "imuposer/core/rotation.h"
#include "imuposer/imu/training_data.h"
#include "imuposer/motion/motion.h"
#include "imuposer/scoring/model_input.h"

namespace imuposer::test {

// ../shared/data (as configured), or "" when absent.
inline std::string shared_data_dir() {
  const std::filesystem::path p(IMUPOSER_SHARED_DATA_DIR);
  std::error_code ec;
  return std::filesystem::is_directory(p, ec) ? p.string() : std::string();
}

// The embedded default body, loaded once.
inline const BodyModel& default_body() {
  static const BodyModel b = load_body_or_default("");
  return b;
}

// Frames × 60 uniform values in [−1, 1] (std::rand seeded with `seed`): a model input of no meaning.
inline ModelMatrix random_model_input(int frames, unsigned seed) {
  std::srand(seed);
  return ModelMatrix::Random(frames, kModelInputWidth);
}

// A fresh, empty folder for the running test, under the system temp folder.
// The mean absolute difference of two images of one size over their RGB channels (0–255).
inline double mean_abs_difference(const Image& a, const Image& b) {
  double sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) sum += std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c]));
  return sum / (3.0 * a.width * a.height);
}

inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto p = std::filesystem::temp_directory_path() /
                 ("imuposer-test-" + std::string(info->test_suite_name()) + "-" + info->name());
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// The message of the InputError that `f` throws, or "" when it throws none.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A walking-like SMPL motion: the left hip and elbow swing, the root moves forward; `frames` at `fps`.
inline Motion walking_motion(int frames, double fps, double phase) {
  Motion m;
  m.fps = fps;
  for (int f = 0; f < frames; ++f) {
    Pose p = identity_pose(24);
    const double t = f / fps;
    p.rotations[1] = axis_angle_to_matrix(Eigen::Vector3d(0.5 * std::sin(6 * t + phase), 0, 0));
    p.rotations[18] = axis_angle_to_matrix(Eigen::Vector3d(0, -0.8 - 0.3 * std::sin(6 * t), 0));
    p.translation = Eigen::Vector3d(0.2 * t, 0, 1.0 * t);
    m.frames.push_back(p);
  }
  return m;
}

// Shards under DIR/shards of two walking clips: subject a trains, subject b validates.
inline SynthOptions two_subject_shards(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "motions" / "a");
  std::filesystem::create_directories(dir / "motions" / "b");
  write_amass_motion(walking_motion(300, 60, 0.0), (dir / "motions" / "a" / "clip.npz").string());
  write_amass_motion(walking_motion(200, 60, 1.0), (dir / "motions" / "b" / "clip.npz").string());
  SynthOptions so;
  so.motions_dir = (dir / "motions").string();
  so.out_dir = (dir / "shards").string();
  so.val_subjects = {"b"};
  synthesize_dataset(default_body(), so);
  return so;
}

// A 3-joint chain along +X (root at the origin, joints at x = 0, 1, 2) with 4 vertices:
// v0 at (0.5, 0, 0) on joint 0, v1 at (1.5, 0, 0) on joint 1, v2 at (2.5, 0, 0) on joint 2,
// v3 at (1.0, 1.0, 0) half on joints 0 and 1. Regressor: joint j = vertex mean of a helper set chosen
// so that the rest joints are exactly (0,0,0), (1,0,0), (2,0,0).
inline BodyModel chain_body() {
  BodyModel b;
  b.name = "chain";
  b.v_template.resize(4, 3);
  b.v_template << 0.5, 0, 0, 1.5, 0, 0, 2.5, 0, 0, 1.0, 1.0, 0;
  b.faces.resize(2, 3);
  b.faces << 0, 1, 3, 1, 2, 3;
  b.parents = {-1, 0, 1};
  b.joint_names = {"root", "middle", "tip"};
  std::vector<Eigen::Triplet<double>> r = {{0, 0, 1.5}, {0, 1, -0.5}, {1, 0, 0.5},
                                           {1, 1, 0.5}, {2, 1, 0.5},  {2, 2, 0.5}};
  b.joint_regressor.resize(3, 4);
  b.joint_regressor.setFromTriplets(r.begin(), r.end());
  std::vector<Eigen::Triplet<double>> w = {{0, 0, 1.0}, {1, 1, 1.0}, {2, 2, 1.0}, {3, 0, 0.5}, {3, 1, 0.5}};
  b.skinning_weights.resize(4, 3);
  b.skinning_weights.setFromTriplets(w.begin(), w.end());
  b.sites["tip"] = 2;
  return b;
}

}  // namespace imuposer::test
