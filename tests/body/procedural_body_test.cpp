#include "imuposer/body/procedural_body.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <map>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/smpl_skeleton.h"
#include "test_support.h"

namespace imuposer {
namespace {

// Shared by the tests below: generating takes about a second.
const BodyModel& generated() {
  static const BodyModel b = generate_procedural_body();
  return b;
}

TEST(ProceduralBody, IsAnAdultInSmplsSchema) {
  const BodyModel& b = generated();
  EXPECT_GE(b.vertex_count(), 6000);
  EXPECT_EQ(b.joint_count(), 24);
  EXPECT_EQ(b.joint_names[15], "head");
  EXPECT_NEAR(b.height(), 1.70, 0.05);
  validate_body_model(b, "generated");
  // The joint regressor reproduces the designed joints.
  EXPECT_LT((b.rest_joints() - procedural_rest_joints()).cwiseAbs().maxCoeff(), 2e-3);
  // T-pose: arms horizontal, wrists beside the shoulders in height.
  const Vertices J = b.rest_joints();
  EXPECT_NEAR(J(20, 1), J(16, 1), 0.01);
  EXPECT_GT(J(20, 0), 0.6);  // left is +X
  EXPECT_LT(J(21, 0), -0.6);
  EXPECT_NEAR(b.v_template.col(1).minCoeff(), 0.0, 0.01);  // soles on the ground
}

TEST(ProceduralBody, SkinIsClosedWatertightAndOutwardFacing) {
  const BodyModel& b = generated();
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index t = 0; t < b.faces.rows(); ++t)
    for (int c = 0; c < 3; ++c) ++directed[{b.faces(t, c), b.faces(t, (c + 1) % 3)}];
  int bad = 0;
  for (const auto& [e, n] : directed) {
    // Manifold and consistently oriented: each directed edge once, its reverse exactly once.
    const auto rev = directed.find({e.second, e.first});
    if (n != 1 || rev == directed.end() || rev->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0);
  // Euler characteristic 2: one closed surface of genus 0.
  const long edges = static_cast<long>(directed.size()) / 2;
  EXPECT_EQ(b.vertex_count() - edges + b.faces.rows(), 2);
  // Positive enclosed volume (divergence theorem) of a plausible adult (~0.065 m³).
  double vol = 0;
  for (Eigen::Index t = 0; t < b.faces.rows(); ++t)
    vol += b.v_template.row(b.faces(t, 0)).dot(b.v_template.row(b.faces(t, 1)).cross(b.v_template.row(b.faces(t, 2)))) /
           6.0;
  EXPECT_GT(vol, 0.045);
  EXPECT_LT(vol, 0.09);
}

TEST(ProceduralBody, WeightsAreSmoothSparseAndNormalized) {
  const BodyModel& b = generated();
  int blended = 0;
  for (int v = 0; v < b.vertex_count(); ++v) {
    const Eigen::RowVectorXd w = b.skinning_weights.row(v);
    EXPECT_NEAR(w.sum(), 1.0, 1e-9);
    EXPECT_LE(b.skinning_weights.row(v).nonZeros(), 4);
    blended += w.maxCoeff() < 0.9;
  }
  // Smooth: a good share of the skin blends several joints (around every joint).
  EXPECT_GT(blended, b.vertex_count() / 10);
}

TEST(ProceduralBody, SitesAreWhereThePaperPutsTheDevices) {
  const BodyModel& b = generated();
  const Vertices J = b.rest_joints();
  for (auto name : kSiteNames) ASSERT_TRUE(b.sites.count(std::string(name))) << name;
  auto site = [&](const char* s) { return Eigen::RowVector3d(b.v_template.row(b.sites.at(s))); };
  // Watch: on top of the wrist (+Y in the palm-down T-pose), within 4 cm of the joint.
  EXPECT_GT(site("lw")(1), J(20, 1));
  EXPECT_LT((site("lw") - J.row(20)).norm(), 0.05);
  EXPECT_GT(site("rw")(1), J(21, 1));
  EXPECT_LT((site("rw") - J.row(21)).norm(), 0.05);
  // Pocket: front (+Z) of the upper thigh, on its own side.
  EXPECT_GT(site("lp")(2), J(1, 2) + 0.03);
  EXPECT_GT(site("lp")(0), 0.0);
  EXPECT_LT(site("rp")(0), 0.0);
  EXPECT_LT(site("lp")(1), J(1, 1));
  EXPECT_GT(site("lp")(1), J(4, 1));
  // Head: the scalp, top of the mesh.
  EXPECT_NEAR(site("h")(1), b.v_template.col(1).maxCoeff(), 0.01);
}

TEST(ProceduralBody, IsDeterministicAndMatchesTheEmbeddedAsset) {
  const BodyModel again = generate_procedural_body();
  EXPECT_EQ(again.v_template, generated().v_template);
  EXPECT_EQ(again.faces, generated().faces);
  const BodyModel shipped = load_default_body();
  ASSERT_EQ(shipped.vertex_count(), generated().vertex_count())
      << "assets/bodies/default_body.npz is stale: run `imuposer body generate`";
  EXPECT_LT((shipped.v_template - generated().v_template).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(shipped.faces, generated().faces);
  EXPECT_EQ(shipped.sites, generated().sites);
  EXPECT_LT(
      (Eigen::MatrixXd(shipped.skinning_weights) - Eigen::MatrixXd(generated().skinning_weights)).cwiseAbs().maxCoeff(),
      1e-9);
}

}  // namespace
}  // namespace imuposer
