#include "imuposer/live/device_stream.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace imuposer {
namespace {

// The truth: a device turning at 2 rad/s about a tilted axis, its acceleration a slow wave.
Eigen::Quaterniond true_orientation(double t) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * t, Eigen::Vector3d(1, 2, 3).normalized()));
}
Eigen::Vector3d true_acceleration(double t) {
  return {std::sin(3 * t), std::cos(2 * t), 0.5};
}

TEST(DeviceStream, JitteredLateAndDuplicatePacketsResampleToTheTruth) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> sample_jitter(-0.002, 0.002), delay(0.004, 0.040);
  const double clock_offset = 1000.0;  // the receiver's clock − the sensor's
  struct Arrival {
    double at;
    StreamSample s;
  };
  std::vector<Arrival> arrivals;
  for (int i = 0; i < 500; ++i) {  // 100 Hz for 5 s, sampled at slightly uneven times
    const double t = 0.01 * i + sample_jitter(rng);
    StreamSample s{t, true_orientation(t), true_acceleration(t)};
    if (i % 2) s.orientation.coeffs() *= -1;  // either sign
    const double arrive = t + clock_offset + delay(rng);
    arrivals.push_back({arrive, s});
    if (i % 20 == 0) arrivals.push_back({arrive + 0.003, s});  // 5 % duplicated
  }
  arrivals.push_back({0.004 + clock_offset + 0.5, arrivals[50].s});  // one very late (a duplicate by now)
  std::sort(arrivals.begin(), arrivals.end(), [](const Arrival& a, const Arrival& b) { return a.at < b.at; });
  DeviceStream stream;
  double worst_deg = 0, worst_acc = 0;
  int ticks = 0;
  std::size_t next = 0;
  for (double tick = clock_offset + 0.2; tick < clock_offset + 4.9; tick += 0.04) {  // 25 Hz
    while (next < arrivals.size() && arrivals[next].at <= tick) {
      stream.add(arrivals[next].s, arrivals[next].at);
      ++next;
    }
    const double asked = tick - 0.06;  // a fixed delay, so the samples around it have arrived
    const auto v = stream.at(asked);
    ASSERT_TRUE(v) << tick - clock_offset;
    ++ticks;
    // The stream's offset is the least-delayed packet's: at most the smallest delay (4 ms) late.
    const double truth_t = asked - clock_offset;
    worst_deg = std::max(worst_deg, v->orientation.angularDistance(true_orientation(truth_t)) * 180 / M_PI);
    worst_acc = std::max(worst_acc, (v->acceleration - true_acceleration(truth_t)).norm());
  }
  EXPECT_EQ(ticks, 118);
  EXPECT_LT(worst_deg, 1.0);  // 2 rad/s × (4 ms offset + interpolation): ≤ ~0.8°
  EXPECT_LT(worst_acc, 0.03);
  EXPECT_EQ(stream.duplicates(), 26);
  EXPECT_GT(stream.late(), 0);
}

// A sender that falls 0.3 s behind (a busy phone): the offset follows it within the kept 2 s, so the
// ticks find samples again instead of staying after the newest one.
TEST(DeviceStream, ASenderFallingBehindIsFollowed) {
  DeviceStream s;
  int found_late = 0;
  for (int i = 0; i < 600; ++i) {
    const double t = 0.01 * i, lag = t < 2.0 ? 0.01 : 0.31;
    s.add({t, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}, t + lag);
    if (t > 4.5 && i % 4 == 0 && s.at(t + lag - 0.06)) ++found_late;
  }
  EXPECT_EQ(found_late, 37);  // every tick from 4.5 s on (the 2 s of memory have passed): 452, 456, … 596
}

TEST(DeviceStream, DropoutsRestartsAndMemoryAreBounded) {
  DeviceStream s;
  for (int i = 0; i < 100; ++i) {
    if (i >= 40 && i < 70) continue;  // 0.3 s without samples
    s.add({0.01 * i, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}, 0.01 * i);
  }
  EXPECT_TRUE(s.at(0.2));
  EXPECT_FALSE(s.at(0.55));  // inside the dropout: no made-up values
  EXPECT_TRUE(s.at(1.4));    // the newest (0.99 s) held for up to 0.5 s
  EXPECT_FALSE(s.at(1.6));   // then the device has stopped
  EXPECT_FALSE(s.at(-0.1));  // before the first
  // Ten minutes at 100 Hz: only the last 2 s are kept.
  DeviceStream long_run;
  for (int i = 0; i < 60000; ++i)
    long_run.add({0.01 * i, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}, 0.01 * i);
  EXPECT_LE(long_run.size(), 202u);
  // Issue 28: sensor times 1 µs apart never span keep_s: the count bounds what is kept (and so each add's cost).
  DeviceStream flood;
  for (int i = 0; i < 20000; ++i)
    flood.add({1e-6 * i, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}, 1e-6 * i);
  EXPECT_EQ(flood.size(), StreamOptions{}.max_samples);
  // The app restarts: its sensor clock begins again, so the stream does.
  long_run.add({0.5, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}, 600.5);
  EXPECT_EQ(long_run.restarts(), 1);
  EXPECT_EQ(long_run.size(), 1u);
  EXPECT_NEAR(*long_run.newest_time(), 600.5, 1e-9);
}

}  // namespace
}  // namespace imuposer
