#include "imuposer/live/placement_classifier.h"

#include <gtest/gtest.h>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"

namespace imuposer {
namespace {

// A phone turning at `rate` rad/s about its x axis, upright (its y along the world's Z), for 2 s at 50 Hz.
std::deque<PlacementSample> turning(double rate, double acc) {
  std::deque<PlacementSample> w;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 50.0;
    PlacementSample s;
    s.time = t;
    s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())) *
                    Eigen::Quaterniond(Eigen::AngleAxisd(rate * t, Eigen::Vector3d::UnitX()));
    s.acceleration = Eigen::Vector3d(0, acc * std::sin(6 * t), 0);
    w.push_back(s);
  }
  return w;
}

TEST(PlacementClassifier, FeaturesOfHandMadeWindows) {
  const PlacementFeatures still = *placement_features(turning(0, 0));
  // Upright (device y along world Z: up in the device frame is +y).
  EXPECT_NEAR(still[0], 0, 1e-9);
  EXPECT_NEAR(still[1], 1, 1e-9);
  EXPECT_NEAR(still[2], 0, 1e-9);
  EXPECT_NEAR(still[3], 0, 1e-9);  // no spread
  EXPECT_NEAR(still[4], 0, 1e-9);  // no rotation
  const PlacementFeatures spin = *placement_features(turning(0.5, 2));
  EXPECT_NEAR(spin[4], 0.5, 1e-6);  // rad/s
  EXPECT_NEAR(spin[5], 0, 1e-6);
  // Up turns through 1 rad over the window: the mean's length is |(sin 1, 1 − cos 1)|.
  EXPECT_NEAR(spin[3], 1 - std::hypot(std::sin(1.0), 1 - std::cos(1.0)), 2e-3);
  EXPECT_NEAR(spin[6], 2 * 2 / M_PI, 0.1);  // mean |2 sin| over whole periods ≈ 4/π
  std::deque<PlacementSample> short_window = turning(0, 0);
  short_window.resize(20);  // 0.38 s
  EXPECT_FALSE(placement_features(short_window));
}

TEST(PlacementClassifier, FitsSeparableWindowsDeterministicallyAndRoundTrips) {
  std::vector<PlacementFeatures> x;
  std::vector<int> y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(*placement_features(turning(0.1 + 0.01 * i, 0.5)));  // "pocket": slow
    y.push_back(0);
    x.push_back(*placement_features(turning(2.0 + 0.05 * i, 3)));  // "hand": fast
    y.push_back(1);
  }
  const PlacementModel m = fit_placement_model(x, y, 3, 1e-4, 500);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(m.p_hand(x[i]) >= 0.5, y[i] == 1) << i;
  const PlacementModel again = fit_placement_model(x, y, 3, 1e-4, 500);
  EXPECT_EQ(m.p_hand(x[0]), again.p_hand(x[0]));
  const PlacementModel read = placement_model_from_json(placement_model_to_json(m), "t");
  for (const PlacementFeatures& f : x) EXPECT_NEAR(read.p_hand(f), m.p_hand(f), 1e-12);
  EXPECT_THROW(fit_placement_model(x, std::vector<int>(x.size(), 1)), std::invalid_argument);
  EXPECT_THROW(placement_model_from_json("{\"kind\": 3}", "t"), InputError);
}

TEST(PlacementClassifier, TheTrackerDecidesWithHysteresis) {
  std::vector<PlacementFeatures> x;
  std::vector<int> y;
  for (int i = 0; i < 20; ++i) {
    x.push_back(*placement_features(turning(0.1 + 0.01 * i, 0.5)));
    y.push_back(0);
    x.push_back(*placement_features(turning(2.0 + 0.05 * i, 3)));
    y.push_back(1);
  }
  const PlacementModel m = fit_placement_model(x, y, 0, 1e-4, 500);
  PlacementTracker t(m);
  EXPECT_FALSE(t.in_hand());
  for (const PlacementSample& s : turning(0.1, 0.5)) t.add(s);
  ASSERT_TRUE(t.in_hand());
  EXPECT_FALSE(*t.in_hand());
  double t0 = 2.02;
  for (PlacementSample s : turning(2.5, 3)) {
    s.time += t0;
    t.add(s);
  }
  EXPECT_TRUE(*t.in_hand());
}

// Issue 28: samples 1 µs apart never span the window's seconds; the count bounds it (it grew without
// bound, its features recomputed over all of it every 5 samples).
TEST(PlacementClassifier, TheTrackersWindowIsBoundedByCount) {
  const PlacementModel m = shipped_placement_model();
  PlacementTracker t(m);
  PlacementSample s = turning(0.1, 0.5).front();
  for (int i = 0; i < 20000; ++i) {
    s.time = 1e-6 * i;
    t.add(s);
  }
  EXPECT_EQ(t.window_size(), PlacementTracker::kMaxWindowSamples);
}

// The shipped model on virtual phones of the sample clips (people it never saw).
TEST(PlacementClassifier, TheShippedModelTellsPocketsFromHands) {
  const BodyModel body = load_default_body();
  std::vector<PlacementFeatures> x;
  std::vector<int> y;
  const std::string dir = std::string(IMUPOSER_SOURCE_DIR) + "/samples/mocap/";
  ASSERT_GT(placement_windows(body, {dir + "walk.npz", dir + "jog.npz", dir + "throw.npz"}, 1, x, y), 0);
  long right = 0;
  for (std::size_t i = 0; i < x.size(); ++i) right += (shipped_placement_model().p_hand(x[i]) >= 0.5) == (y[i] == 1);
  EXPECT_GE(static_cast<double>(right) / x.size(), 0.75) << right << " of " << x.size();
}

}  // namespace
}  // namespace imuposer
