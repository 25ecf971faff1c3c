// DIP-IMU sequences as the official preprocessing reads them (pose/imu/dip_imu.h), on pickles that
// Python writes in DIP's layout (tests/core/write_test_pickles.py).
#include "imuposer/imu/dip_imu.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "imuposer/core/error.h"
#include "imuposer/core/npz.h"
#include "imuposer/core/text_file.h"
#include "test_pickles.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

std::vector<double> npy_doubles(const std::string& name) {
  return parse_npy(read_binary_file((test::python_pickle_dir() / name).string(), "npy"), name).to_doubles();
}

TEST(DipImu, FillClosesEightFramesInFourPassesAndLeavesTheNinth) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x = {1, nan, nan, nan, nan, nan, nan, nan, nan, 10, 11};  // a gap of 8
  fill_nan_from_neighbours(x, x.size(), 1, 4);
  EXPECT_EQ(x, (std::vector<double>{1, 1, 1, 1, 1, 10, 10, 10, 10, 10, 11}));
  std::vector<double> y = {1, nan, nan, nan, nan, nan, nan, nan, nan, nan, 11};  // a gap of 9
  fill_nan_from_neighbours(y, y.size(), 1, 4);
  EXPECT_TRUE(std::isnan(y[5]));
  EXPECT_EQ(y[4], 1);
  EXPECT_EQ(y[6], 11);
  // Element-wise: a NaN in one component takes that component only.
  std::vector<double> z = {1, 2, nan, 4, 5, 6};
  fill_nan_from_neighbours(z, 3, 2, 1);
  EXPECT_EQ(z, (std::vector<double>{1, 2, 1, 4, 5, 6}));
}

TEST(DipImu, ReadsTheFiveSensorsFillsAndTrimsAsTheOfficialCode) {
  if (test::python_pickle_dir().empty()) GTEST_SKIP() << test::kNeedPythonPickles;
  std::string why;
  const auto seq = read_dip_imu_sequence((test::python_pickle_dir() / "dip_py2.pkl").string(), why);
  ASSERT_TRUE(seq) << why;
  const int n = 80, kept = n - 2 * kDipTrimFrames;
  EXPECT_EQ(seq->motion.frame_count(), kept);
  EXPECT_EQ(seq->imu.frame_count(), kept);
  EXPECT_EQ(seq->motion.fps, 60.0);
  const std::vector<double> acc = npy_doubles("dip.acc.npy"), ori = npy_doubles("dip.ori.npy");
  const auto acc_at = [&](int t, int sensor, int c) { return acc[(t * 17 + sensor) * 3 + c]; };
  for (int l = 0; l < kLocationCount; ++l)  // frame 10 of the source is frame 4 after the trim
    for (int c = 0; c < 3; ++c) EXPECT_EQ(seq->imu.acceleration[4][l][c], acc_at(10, kDipSensorOfLocation[l], c));
  // lw (sensor 7) was NaN in frames 30–32: 30 and 31 from 29, 32 from 33.
  EXPECT_EQ(seq->imu.acceleration[30 - 6][0][1], acc_at(29, 7, 1));
  EXPECT_EQ(seq->imu.acceleration[31 - 6][0][1], acc_at(29, 7, 1));
  EXPECT_EQ(seq->imu.acceleration[32 - 6][0][1], acc_at(33, 7, 1));
  // h (sensor 0) orientation NaN in 50–52.
  EXPECT_EQ(seq->imu.orientation[52 - 6][4](0, 1), ori[((53 * 17) + 0) * 9 + 1]);
  EXPECT_EQ(seq->imu.orientation[20][2](0, 1), ori[((26 * 17) + 9) * 9 + 1]);  // lp = sensor 9
  // The pose: gt's axis-angle, trimmed, through the motion (round trip 1e-9).
  const fs::path dir = test::scratch_dir();
  write_amass_motion(seq->motion, (dir / "m.npz").string());
  const std::vector<double> poses = read_npz((dir / "m.npz").string()).at("poses").to_doubles(),
                            gt = npy_doubles("dip.gt.npy");
  ASSERT_EQ(poses.size(), static_cast<std::size_t>(kept * 72));
  for (int t = 0; t < kept; t += 7)
    for (int k = 0; k < 72; ++k) EXPECT_NEAR(poses[t * 72 + k], gt[(t + 6) * 72 + k], 1e-9) << t << " " << k;
}

TEST(DipImu, SkipsSequencesWithNaNLeftAndNamesKeysOutOfTheLayout) {
  if (test::python_pickle_dir().empty()) GTEST_SKIP() << test::kNeedPythonPickles;
  std::string why;
  EXPECT_FALSE(read_dip_imu_sequence((test::python_pickle_dir() / "dip_gap.pkl").string(), why));
  EXPECT_EQ(why, "NaN left after filling (in imu_acc)");
  const std::string missing = (test::python_pickle_dir() / "dip_missing_ori.pkl").string();
  EXPECT_EQ(error_of([&] { read_dip_imu_sequence(missing, why); }),
            missing + ":imu_ori: missing (a DIP-IMU file holds imu_acc, imu_ori and gt)");
  const std::string sixteen = (test::python_pickle_dir() / "dip_16_sensors.pkl").string();
  EXPECT_EQ(error_of([&] { read_dip_imu_sequence(sixteen, why); }),
            sixteen + ":imu_acc: shape (80, 16, 3) (expected (N, 17, 3))");
}

}  // namespace
}  // namespace imuposer
