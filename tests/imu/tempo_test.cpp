#include "imuposer/imu/tempo.h"

#include <gtest/gtest.h>

#include <cmath>

#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

double rms(const ImuSequence& s, int l, long n) {
  double sum = 0;
  for (long i = 0; i < n; ++i) sum += s.acceleration[i][l].squaredNorm();
  return std::sqrt(sum / static_cast<double>(n));
}

// Source times i · f: counts and interpolation weights; a factor ≤ 0 is refused.
TEST(Tempo, SamplesReadTheSourceAtScaledTimes) {
  const std::vector<TempoSample> fast = tempo_samples(11, 100, 1.25);
  ASSERT_EQ(fast.size(), 9u);  // 0, 1.25, …, 10.0
  EXPECT_EQ(fast[1].frame, 1);
  EXPECT_NEAR(fast[1].u, 0.25, 1e-12);
  EXPECT_EQ(fast[8].frame, 10);
  EXPECT_EQ(fast[8].u, 0.0);
  EXPECT_EQ(tempo_samples(11, 4, 0.8).size(), 4u);   // at most `wanted`
  EXPECT_EQ(tempo_samples(11, 100, 0.8).size(), 13u);  // 0 … 9.6
  EXPECT_EQ(tempo_samples(1, 5, 2.0).size(), 1u);
  EXPECT_THROW(tempo_samples(10, 5, 0.0), std::exception);
}

// A point moving as A sin(ωt) has acceleration −Aω² sin(ωt); played f times as fast it is
// −A(fω)² sin(fωt): change_tempo gives that within the linear interpolation's error (0.5 %).
TEST(Tempo, AccelerationsScaleWithTheSquareOfTheFactor) {
  ImuSequence s;
  s.fps = 25;
  const double A = 0.3, w = 4.0;
  for (int i = 0; i < 200; ++i) {
    const double t = i / s.fps;
    std::array<Eigen::Vector3d, kLocationCount> a;
    std::array<Eigen::Matrix3d, kLocationCount> r;
    for (int l = 0; l < kLocationCount; ++l) {
      a[l] = Eigen::Vector3d(-A * w * w * std::sin(w * t), 0, 0);
      r[l] = axis_angle_to_matrix(Eigen::Vector3d(0, 0.5 * t, 0));
    }
    s.acceleration.push_back(a);
    s.orientation.push_back(r);
  }
  for (double f : {0.8, 1.25}) {
    const ImuSequence out = change_tempo(s, f, 125);
    ASSERT_EQ(out.frame_count(), 125);
    for (int i = 0; i < out.frame_count(); ++i) {
      const double t = i / s.fps;
      EXPECT_NEAR(out.acceleration[i][2].x(), -A * f * f * w * w * std::sin(f * w * t), 0.005 * A * f * f * w * w);
      EXPECT_LT(rotation_angle_between(out.orientation[i][2], axis_angle_to_matrix(Eigen::Vector3d(0, 0.5 * f * t, 0))),
                1e-9);
    }
  }
}

// Resampling the synthesized IMUs stands in for resynthesizing a faster or slower motion: on a walk
// played at 0.8× and 1.25× (its frames at another rate), the per-site acceleration RMS of change_tempo is
// within 5 % of the resynthesized one's and the samples' RMS difference within 15 % of it (the smoothing
// spans other times).
TEST(Tempo, ResampledImusMatchAResynthesizedFasterOrSlowerMotion) {
  const Motion walk = test::walking_motion(400, 100, 0.3);
  const ImuSequence base = synthesize_imus(test::default_body(), walk, 25);
  for (double f : {0.8, 1.25}) {
    Motion faster = walk;
    faster.fps = walk.fps * f;
    const ImuSequence exact = synthesize_imus(test::default_body(), faster, 25);
    const ImuSequence approx = change_tempo(base, f, exact.frame_count());
    const long n = std::min<long>(exact.frame_count(), approx.frame_count());
    ASSERT_GT(n, 60);
    for (int l : {0, 2}) {  // left wrist and left pocket move
      const double r = rms(exact, l, n);
      EXPECT_NEAR(rms(approx, l, n) / r, 1.0, 0.05) << "f " << f << " location " << l;
      double diff = 0;
      for (long i = 0; i < n; ++i) diff += (exact.acceleration[i][l] - approx.acceleration[i][l]).squaredNorm();
      EXPECT_LT(std::sqrt(diff / static_cast<double>(n)), 0.15 * r) << "f " << f << " location " << l;
    }
  }
}

// Log-uniform in [low, high], repeatable per seed; exactly 1 (and no draw) when off.
TEST(Tempo, DrawsAreLogUniformAndSeeded) {
  std::mt19937_64 a(5), b(5);
  double log_sum = 0;
  for (int i = 0; i < 4000; ++i) {
    const double f = draw_tempo(0.8, 1.25, a);
    EXPECT_EQ(f, draw_tempo(0.8, 1.25, b));
    EXPECT_GE(f, 0.8);
    EXPECT_LE(f, 1.25);
    log_sum += std::log(f);
  }
  EXPECT_NEAR(log_sum / 4000, 0.0, 0.01);  // log 0.8 = −log 1.25: symmetric about 1 in log
  std::mt19937_64 c(5), d(5);
  EXPECT_EQ(draw_tempo(1, 1, c), 1.0);
  EXPECT_EQ(c(), d());
}

}  // namespace
}  // namespace imuposer
