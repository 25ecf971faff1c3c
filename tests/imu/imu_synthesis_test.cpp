#include "imuposer/imu/imu_synthesis.h"

#include <gtest/gtest.h>

#include <cmath>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/skinning.h"
#include "imuposer/core/error.h"
#include "imuposer/core/npz.h"
#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// BROAD: a real IMU with optical ground truth. The free acceleration synthesized from the optical
// positions must match the accelerometer rotated into the world (ENU) by the optical orientation,
// minus gravity: correlation ≥ 0.98 on every axis at 25 Hz. Optical dropouts (NaN rows) split the
// trial into segments, each processed on its own.
TEST(ImuSynthesis, MatchesARealAccelerometerOnBroad) {
  const std::string dir = test::shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "shared data absent (" IMUPOSER_SHARED_DATA_DIR "): BROAD check skipped";
  int trials = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/imu-real/broad")) {
    if (entry.path().extension() != ".npz") continue;
    ++trials;
    const NpzArchive a = read_npz(entry.path().string());
    const double fs = a.at("sampling_rate").to_doubles()[0];
    const std::vector<double> pos = a.at("opt_pos").to_doubles(), quat = a.at("opt_quat").to_doubles(),
                              acc = a.at("imu_acc").to_doubles();
    const std::vector<std::int64_t> moving = a.at("movement").to_int64();
    const long n = static_cast<long>(moving.size());
    std::array<std::vector<double>, 3> synth, real;
    long start = 0;
    while (start < n) {
      auto valid = [&](long i) {
        for (int c = 0; c < 3; ++c)
          if (!std::isfinite(pos[3 * i + c]) || !std::isfinite(acc[3 * i + c])) return false;
        for (int c = 0; c < 4; ++c)
          if (!std::isfinite(quat[4 * i + c])) return false;
        return true;
      };
      while (start < n && !valid(start)) ++start;
      long end = start;
      while (end < n && valid(end)) ++end;
      if (end - start >= static_cast<long>(2 * fs)) {  // segments of at least 2 s
        Track p(end - start, 3), f(end - start, 3);
        for (long i = start; i < end; ++i) {
          p.row(i - start) << pos[3 * i], pos[3 * i + 1], pos[3 * i + 2];
          const Eigen::Matrix3d R =
              quaternion_to_matrix(Eigen::Vector4d(quat[4 * i], quat[4 * i + 1], quat[4 * i + 2], quat[4 * i + 3]));
          f.row(i - start) =
              (R * Eigen::Vector3d(acc[3 * i], acc[3 * i + 1], acc[3 * i + 2]) - Eigen::Vector3d(0, 0, 9.81))
                  .transpose();
        }
        const Track s = synthetic_acceleration(p, fs, 25.0);
        const Track r = moving_average(resample_linear(f, fs, 25.0), 5);
        for (long i = 0; i < s.rows(); ++i) {
          const long src = start + std::min<long>(static_cast<long>(std::lround(i * fs / 25.0)), end - start - 1);
          if (!moving[src]) continue;
          for (int c = 0; c < 3; ++c) {
            synth[c].push_back(s(i, c));
            real[c].push_back(r(i, c));
          }
        }
      }
      start = end;
    }
    ASSERT_GT(synth[0].size(), 500u) << entry.path();
    for (int c = 0; c < 3; ++c) {
      const double rho = correlation(synth[c], real[c]);
      EXPECT_GE(rho, 0.98) << entry.path().filename() << " axis "
                           << "xyz"[c];
      std::cout << "[ BROAD    ] " << entry.path().filename().string() << " axis "
                << "xyz"[c] << ": correlation " << rho << "\n";
    }
  }
  EXPECT_EQ(trials, 2);
}

TEST(ImuSynthesis, AccelerationOfKnownTracks) {
  // Constant acceleration (2, −1, 0.5) m/s² sampled at 60 Hz: exact at every output sample.
  const int n = 121;
  Track p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = i / 60.0;
    p.row(i) << t * t, -0.5 * t * t, 0.25 * t * t;
  }
  const Track a = synthetic_acceleration(p, 60.0, 25.0);
  EXPECT_EQ(a.rows(), 51);  // 2 s at 25 Hz
  for (long i = 0; i < a.rows(); ++i) EXPECT_LT((a.row(i) - Eigen::RowVector3d(2, -1, 0.5)).norm(), 1e-6) << i;
  // A 1 Hz sine of amplitude 0.1 m at 120 Hz: −(2π)² · 0.1 · sin, scaled by the smoothing's gain at
  // 1 Hz (the 5-frame average at 25 Hz, and the 5-sample box at 120 Hz), within 2 % of the peak.
  Track s(241, 3);
  for (int i = 0; i < 241; ++i) s.row(i) << 0.1 * std::sin(2 * M_PI * i / 120.0), 0, 0;
  const Track sa = synthetic_acceleration(s, 120.0, 25.0);
  auto box_gain = [](int taps, double fs) {
    double g = 0;
    for (int k = -taps / 2; k <= taps / 2; ++k) g += std::cos(2 * M_PI * k / fs) / taps;
    return g;
  };
  const double peak = 4 * M_PI * M_PI * 0.1 * box_gain(5, 25.0) * box_gain(5, 120.0);
  for (long i = 3; i + 3 < sa.rows(); ++i)
    EXPECT_NEAR(sa(i, 0), -peak * std::sin(2 * M_PI * i / 25.0), 0.02 * peak) << i;
  EXPECT_THROW(synthetic_acceleration(Track(2, 3), 60, 25), InputError);
}

// Virtual IMUs on the default body: acceleration, orientation and the sites' positions.
TEST(ImuSynthesis, VirtualImusOnTheDefaultBody) {
  const BodyModel body = load_default_body();
  Motion m;
  m.fps = 60;
  // Standing still with the left elbow bent, while the whole body accelerates uniformly along +X.
  for (int f = 0; f < 61; ++f) {
    Pose p = identity_pose(24);
    p.rotations[18] = axis_angle_to_matrix(Eigen::Vector3d(0, -1.0, 0));
    const double t = f / 60.0;
    p.translation = Eigen::Vector3d(1.5 * t * t, 0, 0);  // a = 3 m/s²
    m.frames.push_back(p);
  }
  const ImuSequence imu = synthesize_imus(body, m);
  EXPECT_EQ(imu.fps, 25.0);
  EXPECT_EQ(imu.frame_count(), 26);
  GlobalPose g;
  Vertices sites;
  SubsetSkinner(body, std::vector<int>{body.sites.at("lw")}).skin(m.frames[0], sites, g);
  for (int i = 0; i < imu.frame_count(); ++i)
    for (int l = 0; l < kLocationCount; ++l) {
      EXPECT_LT((imu.acceleration[i][l] - Eigen::Vector3d(3, 0, 0)).norm(), 1e-6) << i << " " << kLocationNames[l];
      EXPECT_TRUE(imu.orientation[i][0].isApprox(g.rotations[18], 1e-9));  // the watch turns with the forearm
    }
  // The sites' positions: the skinned site at frames that fall on a motion frame (IMU frame 5 is
  // motion frame 12), halfway between two where one falls between (IMU frame 1 is motion frame 2.4).
  ASSERT_EQ(imu.position.size(), 26u);
  SubsetSkinner(body, std::vector<int>{body.sites.at("lw")}).skin(m.frames[12], sites, g);
  EXPECT_LT((imu.position[5][0] - sites.row(0).transpose()).norm(), 1e-9);
  const Eigen::Vector3d x2 = m.frames[2].translation, x3 = m.frames[3].translation;
  SubsetSkinner(body, std::vector<int>{body.sites.at("lw")}).skin(m.frames[2], sites, g);
  EXPECT_LT((imu.position[1][0] - sites.row(0).transpose() - 0.4 * (x3 - x2)).norm(), 1e-9);
  Motion one = m;
  one.frames.resize(1);
  EXPECT_THROW(synthesize_imus(body, one), InputError);
}

TEST(Motion, AmassRoundTripAndSlerpResampling) {
  const auto dir = test::scratch_dir();
  Motion m;
  m.fps = 50;
  m.betas = Eigen::VectorXd::Constant(10, 0.1);
  for (int f = 0; f < 3; ++f) {
    Pose p = identity_pose(24);
    p.rotations[16] = axis_angle_to_matrix(Eigen::Vector3d(0, 0, 0.4 * f));
    p.translation = Eigen::Vector3d(0.1 * f, 0.9, 0);
    m.frames.push_back(p);
  }
  write_amass_motion(m, (dir / "m.npz").string());
  const Motion r = read_amass_motion((dir / "m.npz").string());
  EXPECT_EQ(r.fps, 50);
  ASSERT_EQ(r.frame_count(), 3);
  EXPECT_TRUE(r.frames[2].rotations[16].isApprox(m.frames[2].rotations[16], 1e-12));
  EXPECT_EQ(r.betas.size(), 10);
  const Motion up = resample(m, 100);
  ASSERT_EQ(up.frame_count(), 5);
  EXPECT_TRUE(
      up.frames[1].rotations[16].isApprox(axis_angle_to_matrix(Eigen::Vector3d(0, 0, 0.2)), 1e-12));  // slerp midpoint
  EXPECT_NEAR(up.frames[1].translation.x(), 0.05, 1e-12);
  EXPECT_THROW(resample(m, 0), InputError);
  NpzArchive bad = read_npz((dir / "m.npz").string());
  bad["mocap_framerate"] = NpyArray::from_doubles(std::vector<double>{0.0}, {});
  write_npz((dir / "zero.npz").string(), bad);
  EXPECT_NE(test::error_of([&] {
              read_amass_motion((dir / "zero.npz").string());
            }).find("mocap_framerate: frame rate 0 Hz is outside 1–1000 Hz"),
            std::string::npos);
  // Implausible rates are refused by name, not run for minutes or blamed on the IMUs (issue 11).
  for (const double fps : {0.001, 1e-6, 1e300, 1001.0}) {
    bad["mocap_framerate"] = NpyArray::from_doubles(std::vector<double>{fps}, {});
    write_npz((dir / "odd.npz").string(), bad);
    EXPECT_NE(test::error_of([&] {
                read_amass_motion((dir / "odd.npz").string());
              }).find("odd.npz:mocap_framerate: frame rate"),
              std::string::npos)
        << fps;
  }
  EXPECT_NO_THROW(check_frame_rate(1.0, "x"));
  EXPECT_NO_THROW(check_frame_rate(1000.0, "x"));
}

}  // namespace
}  // namespace imuposer
