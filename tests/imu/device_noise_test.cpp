#include "imuposer/imu/device_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

// A still sequence: zero acceleration, identity orientation, 25 Hz.
ImuSequence still(int frames) {
  ImuSequence s;
  s.fps = 25;
  s.acceleration.resize(frames);
  s.orientation.resize(frames);
  for (int i = 0; i < frames; ++i)
    for (int l = 0; l < kLocationCount; ++l) {
      s.acceleration[i][l] = Eigen::Vector3d::Zero();
      s.orientation[i][l] = Eigen::Matrix3d::Identity();
    }
  return s;
}

const Arrangement kWatchAndPocketPhone{Phone::right_pocket, Watch::left_wrist, Earbuds::none};

TEST(DeviceNoise, IsDeterministicPerSeedAndTouchesOnlyPresentLocations) {
  ImuSequence a = still(500), b = still(500), c = still(500);
  std::mt19937_64 r1(7), r2(7), r3(8);
  apply_device_noise(a, kWatchAndPocketPhone, NoiseModel::defaults(), r1);
  apply_device_noise(b, kWatchAndPocketPhone, NoiseModel::defaults(), r2);
  apply_device_noise(c, kWatchAndPocketPhone, NoiseModel::defaults(), r3);
  EXPECT_EQ(a.acceleration[123][0], b.acceleration[123][0]);
  EXPECT_NE(a.acceleration[123][0], c.acceleration[123][0]);
  for (int i = 0; i < 500; ++i) {
    EXPECT_EQ(a.acceleration[i][1], Eigen::Vector3d::Zero());  // rw: no device there
    EXPECT_EQ(a.acceleration[i][4], Eigen::Vector3d::Zero());  // h
  }
}

TEST(DeviceNoise, StatisticsFollowTheParameters) {
  NoiseModel m;  // all zero, then one effect at a time
  m.watch.acc_white_noise = 0.2;
  ImuSequence s = still(20000);
  std::mt19937_64 rng(1);
  apply_device_noise(s, kWatchAndPocketPhone, m, rng);
  double ss = 0;
  for (const auto& f : s.acceleration) ss += f[0].squaredNorm();
  EXPECT_NEAR(std::sqrt(ss / (3.0 * 20000)), 0.2, 0.01);  // RMS per axis
  for (const auto& f : s.acceleration)
    EXPECT_EQ(f[3], Eigen::Vector3d::Zero());  // the phone has no noise in this model

  NoiseModel drift;
  drift.watch.heading_drift_deg_per_min = 3.0;
  double sum_sq = 0;
  const int runs = 200;
  for (int r = 0; r < runs; ++r) {
    ImuSequence d = still(25 * 60 + 1);  // one minute
    std::mt19937_64 g(100 + r);
    apply_device_noise(d, kWatchAndPocketPhone, drift, g);
    const double angle = rotation_angle_between(Eigen::Matrix3d::Identity(), d.orientation.back()[0]) * 180 / M_PI;
    sum_sq += angle * angle;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / runs), 3.0, 0.5);  // σ of the heading after a minute

  NoiseModel drops;
  drops.watch.drop_rate = 0.1;
  drops.watch.acc_white_noise = 0.1;
  ImuSequence p = still(20000);
  std::mt19937_64 g2(3);
  apply_device_noise(p, kWatchAndPocketPhone, drops, g2);
  int held = 0;
  for (int i = 1; i < 20000; ++i) held += p.acceleration[i][0] == p.acceleration[i - 1][0];
  EXPECT_NEAR(held / 20000.0, 0.1, 0.01);
}

TEST(DeviceNoise, WhichDeviceServesALocation) {
  const NoiseModel m = NoiseModel::defaults();
  EXPECT_EQ(device_noise_at(m, {Phone::left_hand, Watch::left_wrist, Earbuds::none}, Location::lw), &m.watch);
  EXPECT_EQ(device_noise_at(m, {Phone::left_hand, Watch::none, Earbuds::none}, Location::lw), &m.phone);
  EXPECT_EQ(device_noise_at(m, {Phone::none, Watch::none, Earbuds::case_left_pocket}, Location::lp), &m.earbuds);
  EXPECT_EQ(device_noise_at(m, {Phone::head, Watch::none, Earbuds::none}, Location::h), &m.phone);
  EXPECT_EQ(device_noise_at(m, {Phone::head, Watch::none, Earbuds::none}, Location::lw), nullptr);
}

TEST(DeviceNoise, DrawnArrangementsGiveTheCombinationAndCoverItsDevices) {
  std::mt19937_64 rng(3);
  for (const LocationSet& c : supported_combinations()) {
    std::set<std::string> seen, expected;
    for (const Arrangement& a : valid_arrangements())
      if (a.locations() == c) expected.insert(a.name());
    for (int i = 0; i < 200; ++i) {
      const Arrangement a = draw_arrangement(c, rng);
      EXPECT_EQ(a.locations(), c);
      seen.insert(a.name());
    }
    EXPECT_EQ(seen, expected) << c.name();  // every arrangement of the set is drawn
  }
  EXPECT_NE(test::error_of([&] {
              draw_arrangement(parse_location_set("lw_rw_lp_rp_h"), rng);
            }).find("no device arrangement gives the locations 'lw_rw_lp_rp_h'"),
            std::string::npos);
}

TEST(DeviceNoise, JsonOverridesDefaultsAndRejectsBadFields) {
  const auto dir = test::scratch_dir();
  std::ofstream(dir / "n.json") << R"({"watch": {"acc_white_noise": 0.5}, "earbuds": {"drop_rate": 0.0}})";
  const NoiseModel m = NoiseModel::from_json_file((dir / "n.json").string());
  EXPECT_EQ(m.watch.acc_white_noise, 0.5);
  EXPECT_EQ(m.watch.acc_bias, NoiseModel::defaults().watch.acc_bias);
  EXPECT_EQ(m.earbuds.drop_rate, 0.0);
  std::ofstream(dir / "bad1.json") << R"({"tablet": {}})";
  EXPECT_NE(test::error_of([&] {
              NoiseModel::from_json_file((dir / "bad1.json").string());
            }).find("bad1.json:tablet: unknown device"),
            std::string::npos);
  std::ofstream(dir / "bad2.json") << R"({"phone": {"acc_bias": -1}})";
  EXPECT_NE(test::error_of([&] {
              NoiseModel::from_json_file((dir / "bad2.json").string());
            }).find("bad2.json:phone:acc_bias: expected a number"),
            std::string::npos);
  std::ofstream(dir / "bad3.json") << R"({"phone": {"gain": 2}})";
  EXPECT_NE(test::error_of([&] {
              NoiseModel::from_json_file((dir / "bad3.json").string());
            }).find("phone:gain: unknown noise parameter"),
            std::string::npos);
  ImuSequence fast = still(10);
  fast.fps = 60;
  std::mt19937_64 g(1);
  EXPECT_THROW(apply_device_noise(fast, kWatchAndPocketPhone, NoiseModel::defaults(), g), InputError);
}

}  // namespace
}  // namespace imuposer
