#include "imuposer/body/body_family.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "test_support.h"

namespace imuposer {
namespace {

// Every proportion stays in its documented range, the draws span it, and a seed repeats its bodies.
TEST(BodyFamily, ProportionsStayInTheirRangesAndRepeatPerSeed) {
  struct Range {
    double BodyProportions::*field;
    double lo, hi;
  };
  const Range ranges[] = {{&BodyProportions::stature, 0.90, 1.10},
                          {&BodyProportions::arm, 0.96, 1.04},
                          {&BodyProportions::leg, 0.96, 1.04},
                          {&BodyProportions::girth, 0.88, 1.21}};
  std::mt19937_64 rng(7), again(7), other(8);
  std::vector<BodyProportions> draws;
  for (int i = 0; i < 2000; ++i) {
    draws.push_back(draw_proportions(rng));
    const BodyProportions q = draw_proportions(again), r = draw_proportions(other);
    for (const Range& f : ranges) EXPECT_EQ(draws.back().*f.field, q.*f.field);
    if (i == 0) EXPECT_NE(draws.back().stature, r.stature);
  }
  for (const Range& f : ranges) {
    const auto [lo, hi] = std::minmax_element(draws.begin(), draws.end(), [&](const auto& x, const auto& y) {
      return x.*f.field < y.*f.field;
    });
    EXPECT_GE((*lo).*f.field, f.lo);
    EXPECT_LE((*hi).*f.field, f.hi);
    // 2000 uniform draws come within 1 % of the range of each end.
    EXPECT_LT((*lo).*f.field, f.lo + 0.01 * (f.hi - f.lo));
    EXPECT_GT((*hi).*f.field, f.hi - 0.01 * (f.hi - f.lo));
  }
}

// Unit proportions give the body back; a taller, longer-armed, heavier body is as tall, its forearm as
// long and its wrist site as far from the forearm's axis as the factors say.
TEST(BodyFamily, ProportionedBodiesHaveTheDrawnSizes) {
  const BodyModel& body = test::default_body();
  const BodyModel same = proportioned_body(body, {});
  EXPECT_LT((same.v_template - body.v_template).cwiseAbs().maxCoeff(), 1e-12);
  const BodyProportions p{1.08, 1.03, 0.97, 1.15};
  const BodyModel big = proportioned_body(body, p);
  EXPECT_NEAR(big.height() / body.height(), p.stature, 0.015);
  EXPECT_NEAR(big.v_template.col(1).minCoeff(), body.v_template.col(1).minCoeff(), 1e-12);  // feet on the floor
  const Vertices j0 = body.rest_joints(), j1 = big.rest_joints();
  auto length = [](const Vertices& j, int a, int b) { return (j.row(a) - j.row(b)).norm(); };
  // Joints are regressed from the new skin: within 3 mm of the scaled segment.
  EXPECT_NEAR(length(j1, smpl::left_elbow, smpl::left_wrist),
              p.stature * p.arm * length(j0, smpl::left_elbow, smpl::left_wrist), 0.003);
  EXPECT_NEAR(length(j1, smpl::left_knee, smpl::left_ankle),
              p.stature * p.leg * length(j0, smpl::left_knee, smpl::left_ankle), 0.003);
  EXPECT_NEAR(length(j1, smpl::spine1, smpl::spine3), p.stature * length(j0, smpl::spine1, smpl::spine3), 0.003);
  // The watch site's distance from the elbow–wrist axis grows with stature × girth (within 10 %).
  auto off_axis = [](const BodyModel& b, const Vertices& j) {
    const Eigen::Vector3d e = j.row(smpl::left_elbow).transpose(), w = j.row(smpl::left_wrist).transpose();
    const Eigen::Vector3d s = b.v_template.row(b.sites.at("lw")).transpose();
    const Eigen::Vector3d d = (w - e).normalized();
    return ((s - e) - (s - e).dot(d) * d).norm();
  };
  EXPECT_NEAR(off_axis(big, j1) / off_axis(body, j0), p.stature * p.girth, 0.1 * p.stature * p.girth);
}

// SMPL-family betas are N(0, 1) clipped to ±2 on the first ten; MakeHuman's macro weights are a
// partition of one over the universal targets, in [0, 1]; a body without betas is refused, naming it.
TEST(BodyFamily, ShapeDrawsFollowTheBodysShapeSpace) {
  BodyModel smpl_like = test::default_body();
  smpl_like.shape_dirs = Eigen::MatrixXd::Zero(3 * smpl_like.vertex_count(), 16);
  std::mt19937_64 rng(3);
  double sum = 0, sq = 0;
  const int draws = 400;
  for (int i = 0; i < draws; ++i) {
    const Eigen::VectorXd b = draw_shape(smpl_like, rng);
    ASSERT_EQ(b.size(), 16);
    EXPECT_LE(b.head(10).cwiseAbs().maxCoeff(), 2.0);
    EXPECT_EQ(b.tail(6).cwiseAbs().maxCoeff(), 0.0);
    sum += b[0];
    sq += b[0] * b[0];
  }
  EXPECT_NEAR(sum / draws, 0.0, 0.15);
  EXPECT_NEAR(std::sqrt(sq / draws), 0.95, 0.12);  // N(0, 1) clipped at ±2: σ ≈ 0.94

  BodyModel mh = test::default_body();
  mh.shape_names.clear();
  for (const char* g : {"female", "male"})
    for (const char* m : {"minmuscle", "averagemuscle", "maxmuscle"})
      for (const char* w : {"minweight", "averageweight", "maxweight"})
        mh.shape_names.push_back(std::string("macrodetails/universal-") + g + "-young-" + m + "-" + w);
  for (const char* g : {"female", "male"})
    for (const char* h : {"minheight", "maxheight"})
      mh.shape_names.push_back(std::string("macrodetails/height/") + g + "-young-averagemuscle-averageweight-" + h);
  mh.shape_names.push_back("macrodetails/caucasian-male-young");
  mh.shape_dirs = Eigen::MatrixXd::Zero(3 * mh.vertex_count(), static_cast<long>(mh.shape_names.size()));
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd b = draw_shape(mh, rng);
    EXPECT_NEAR(b.head(18).sum(), 1.0, 1e-12);
    EXPECT_GE(b.minCoeff(), 0.0);
    EXPECT_LE(b.maxCoeff(), 1.0);
    EXPECT_LE(b.segment(18, 4).sum(), 1.0 + 1e-12);  // one height direction, split by gender
    EXPECT_EQ(b[22], 0.0);                           // ethnic targets stay at 0
  }
  EXPECT_NE(test::error_of([] {
              std::mt19937_64 r(1);
              draw_shape(test::default_body(), r);
            })
                .find("has no shape blend shapes"),
            std::string::npos);
  EXPECT_EQ(parse_body_family("proportions"), BodyFamily::proportions);
  EXPECT_THROW(parse_body_family("tall"), std::exception);
}

}  // namespace
}  // namespace imuposer
