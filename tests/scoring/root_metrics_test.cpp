// Root-motion metrics (issue 31) on hand-made cases: a prediction that is the truth, one at half the truth's
// speed, standing still (the zero-translation baseline), a clip that does not travel, and cuts.
#include "imuposer/scoring/root_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "imuposer/scoring/results.h"
#include "imuposer/scoring/root_motion.h"
#include "test_support.h"

namespace imuposer {
namespace {

// `seconds` at 25 Hz, standing (identity pose), the root moving along +Z at `speed` m/s from `start`.
Motion glide(double seconds, double speed, Eigen::Vector3d start = Eigen::Vector3d::Zero()) {
  Motion m;
  m.fps = 25;
  const int n = static_cast<int>(seconds * 25) + 1;
  for (int f = 0; f < n; ++f) {
    Pose p = identity_pose(24);
    p.translation = start + Eigen::Vector3d(0, 0, speed * f / 25.0);
    m.frames.push_back(p);
  }
  return m;
}

TEST(RootErrors, APerfectPredictionScoresZeroAndStandingStillScoresTheTruthsTravel) {
  const BodyModel& body = test::default_body();
  const Motion truth = glide(6, 1.0);  // 6 m in 6 s
  const RootErrors e = root_errors(body, truth, truth);
  ASSERT_EQ(e.clips, 1);
  EXPECT_NEAR(e.path_m, 6.0, 1e-9);
  EXPECT_NEAR(e.displacement_1s_cm, 0.0, 1e-9);
  EXPECT_NEAR(e.displacement_5s_cm, 0.0, 1e-9);
  EXPECT_NEAR(e.distance_error_pct, 0.0, 1e-9);
  EXPECT_EQ(e.windows_1s, 151 - 25);
  EXPECT_EQ(e.windows_5s, 151 - 125);
  // Standing still moves 0 while the truth moves 1 m a second.
  EXPECT_NEAR(e.zero_displacement_1s_cm, 100.0, 1e-9);
  EXPECT_NEAR(e.zero_displacement_5s_cm, 500.0, 1e-9);
  // A gliding body's feet slide at the body's speed (its own skating), and not at all standing still.
  EXPECT_NEAR(e.truth_foot_skating_cm_s, 100.0, 1e-6);
  EXPECT_NEAR(e.foot_skating_cm_s, 100.0, 1e-6);
  EXPECT_NEAR(e.zero_foot_skating_cm_s, 0.0, 1e-9);
}

TEST(RootErrors, HalfTheSpeedIsHalfTheDistanceAndHalfTheDisplacement) {
  const BodyModel& body = test::default_body();
  const RootErrors e = root_errors(body, glide(6, 0.5, {3, 0.1, 3}), glide(6, 1.0));
  ASSERT_EQ(e.clips, 1);
  EXPECT_NEAR(e.distance_error_pct, 50.0, 1e-9);
  EXPECT_NEAR(e.distance_error_pct_median, 50.0, 1e-9);
  EXPECT_NEAR(e.displacement_1s_cm, 50.0, 1e-9);  // displacements: the start position does not count
  EXPECT_NEAR(e.displacement_5s_cm, 250.0, 1e-9);
}

TEST(RootErrors, AShortClipIsOneWindowAndAStillOneIsNotScored) {
  const BodyModel& body = test::default_body();
  const RootErrors e = root_errors(body, glide(2, 0.5), glide(2, 1.0));  // 2 s: no 5 s window
  EXPECT_EQ(e.windows_5s, 1);
  EXPECT_NEAR(e.displacement_5s_cm, 100.0, 1e-9);                       // over the whole clip: 1 m vs 2 m
  EXPECT_EQ(root_errors(body, glide(6, 0.1), glide(6, 0.1)).clips, 0);  // 0.6 m of path: does not travel
}

TEST(RootErrors, ACutIsNeitherPathNorDisplacement) {
  const BodyModel& body = test::default_body();
  Motion truth = glide(6, 1.0);
  truth.frames[0].translation = Eigen::Vector3d(0, 0, -4);  // a T-pose frame 4 m away
  const std::vector<Eigen::Vector3d> t = [&] {
    std::vector<Eigen::Vector3d> v;
    for (const Pose& p : truth.frames) v.push_back(p.translation);
    return v;
  }();
  EXPECT_NEAR(path_length(t, root_cuts(truth.frames, 25), 25), 6.0 - 1.0 / 25, 1e-9);
  const RootErrors e = root_errors(body, glide(6, 1.0), truth);
  EXPECT_NEAR(e.displacement_1s_cm, 0.0, 1e-9);  // the windows across the cut are left out
  EXPECT_EQ(e.windows_1s, 151 - 25 - 1);
}

TEST(RootErrors, MeansWeighWindowsAndMediansTakeEveryClip) {
  RootErrors a, b, none;
  a.clips = b.clips = 1;
  a.windows_1s = 10;
  b.windows_1s = 30;
  a.displacement_1s_cm = 10;
  b.displacement_1s_cm = 50;
  a.frames = b.frames = 100;
  a.clip_distance_error_pct = {10};
  b.clip_distance_error_pct = {30};
  a.distance_error_pct = 10;
  b.distance_error_pct = 30;
  a.lowest_vertex_min_cm = -1;
  b.lowest_vertex_min_cm = -4;
  const RootErrors m = mean_root_errors({a, b, none});
  EXPECT_EQ(m.clips, 2);
  EXPECT_NEAR(m.displacement_1s_cm, 40.0, 1e-12);  // (10·10 + 30·50) / 40
  EXPECT_NEAR(m.distance_error_pct, 20.0, 1e-12);
  EXPECT_NEAR(m.distance_error_pct_median, 20.0, 1e-12);
  EXPECT_NEAR(m.lowest_vertex_min_cm, -4.0, 1e-12);
  EXPECT_EQ(mean_root_errors({none}).clips, 0);
}

TEST(RootErrors, ResultsJsonCarriesThemAndReadsThemBackNaNsIncluded) {
  PoseErrors e;
  e.frames = 10;
  e.root = root_errors(test::default_body(), glide(6, 0.5), glide(6, 1.0));
  e.root.lowest_vertex_min_cm = NAN;  // written as null
  e.root.clip_distance_error_pct.push_back(NAN);
  const std::string text = pose_errors_json(e);
  EXPECT_NE(text.find("\"zero_translation\""), std::string::npos);
  const PoseErrors back = parse_pose_errors_json(text, "test");
  EXPECT_EQ(back.root.clips, 1);
  EXPECT_DOUBLE_EQ(back.root.displacement_5s_cm, e.root.displacement_5s_cm);
  EXPECT_DOUBLE_EQ(back.root.zero_displacement_1s_cm, e.root.zero_displacement_1s_cm);
  EXPECT_TRUE(std::isnan(back.root.lowest_vertex_min_cm));
  ASSERT_EQ(back.root.clip_distance_error_pct.size(), 2u);
  EXPECT_TRUE(std::isnan(back.root.clip_distance_error_pct[1]));
  // A pose-only result has no root block.
  EXPECT_EQ(pose_errors_json(PoseErrors{}).find("\"root\""), std::string::npos);
}

}  // namespace
}  // namespace imuposer
