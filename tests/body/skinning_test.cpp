#include "imuposer/body/skinning.h"

#include <gtest/gtest.h>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

TEST(Skinning, MatchesHandComputedBlend) {
  const BodyModel b = test::chain_body();
  Pose p = identity_pose(3);
  p.rotations[1] = axis_angle_to_matrix(Eigen::Vector3d(0, 0, M_PI / 2));  // bend at x = 1
  p.translation = Eigen::Vector3d(0, 0, 1);
  const Vertices v = Skinner(b).skin(p);
  // v0 on the root: unmoved. v1 (1.5,0,0) on joint 1: rotates about (1,0,0) to (1,0.5,0).
  // v2 (2.5,0,0) on joint 2 (child of 1): to (1,1.5,0). v3 (1,1,0) half root, half joint 1:
  // 0.5·(1,1,0) + 0.5·(1 − 1, 1·0 + 0, 0) → 0.5·(1,1,0) + 0.5·(0,0,0) = (0.5,0.5,0).
  EXPECT_TRUE(v.row(0).isApprox(Eigen::RowVector3d(0.5, 0, 1), 1e-12));
  EXPECT_TRUE(v.row(1).isApprox(Eigen::RowVector3d(1, 0.5, 1), 1e-12));
  EXPECT_TRUE(v.row(2).isApprox(Eigen::RowVector3d(1, 1.5, 1), 1e-12));
  EXPECT_TRUE(v.row(3).isApprox(Eigen::RowVector3d(0.5, 0.5, 1), 1e-12));
}

TEST(Skinning, ShapeAndPoseBlendShapesFollowSmplsFormula) {
  BodyModel b = test::chain_body();
  b.shape_dirs = Eigen::MatrixXd::Zero(12, 1);
  b.shape_dirs(3 * 2 + 1, 0) = 0.1;  // beta 0 lifts v2 by 0.1 per unit
  b.pose_dirs = Eigen::MatrixXd::Zero(12, 18);
  b.pose_dirs(3 * 0 + 2, 0) = 1.0;  // v0.z += (R_1 − I)(0,0)
  Pose p = identity_pose(3);
  p.rotations[1] = axis_angle_to_matrix(Eigen::Vector3d(0, 0, M_PI / 2));  // R_1(0,0) − 1 = −1
  Eigen::VectorXd betas(1);
  betas << 2.0;
  const Vertices v = Skinner(b, betas).skin(p);
  EXPECT_TRUE(v.row(0).isApprox(Eigen::RowVector3d(0.5, 0, -1), 1e-12));
  // v2 shaped to (2.5, 0.2, 0), then rotated about (1,0,0) by 90°: (1 − 0.2, 1.5, 0).
  EXPECT_TRUE(v.row(2).isApprox(Eigen::RowVector3d(0.8, 1.5, 0), 1e-12));
  // The joint regressor sees the shaped vertices.
  EXPECT_NEAR(Skinner(b, betas).rest_joints()(2, 1), 0.5 * 0.2, 1e-12);
}

TEST(Skinning, SubsetSkinnerMatchesFullSkinning) {
  const BodyModel b = load_default_body();
  Pose p = identity_pose(b.joint_count());
  for (int j = 0; j < b.joint_count(); ++j)
    p.rotations[j] = axis_angle_to_matrix(Eigen::Vector3d(0.1 * j, -0.05 * j, 0.03 * j) / 4);
  p.translation = Eigen::Vector3d(0.2, 0.1, -0.3);
  const Vertices full = Skinner(b).skin(p);
  std::vector<int> ids;
  for (const auto& [name, v] : b.sites) ids.push_back(v);
  Vertices sites;
  GlobalPose g;
  SubsetSkinner(b, ids).skin(p, sites, g);
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_TRUE(sites.row(i).isApprox(full.row(ids[i]), 1e-12));
}

TEST(Skinning, IdentityPoseReturnsTheTemplate) {
  const BodyModel b = load_default_body();
  const Vertices v = Skinner(b).skin(identity_pose(b.joint_count()));
  EXPECT_LT((v - b.v_template).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Skinning, BendingTheLeftElbowMovesOnlyLeftForearmAndHand) {
  const BodyModel b = load_default_body();
  const int elbow = smpl_joint_index("left_elbow");
  Pose p = identity_pose(b.joint_count());
  p.rotations[elbow] = axis_angle_to_matrix(Eigen::Vector3d(0, -1.4, 0));
  const Vertices v = Skinner(b).skin(p);
  const Vertices J = b.rest_joints();
  // Joints below the elbow in the tree.
  std::vector<bool> below(b.joint_count(), false);
  below[elbow] = true;
  for (int j = 1; j < b.joint_count(); ++j) below[j] = below[j] || below[b.parents[j]];
  int moved = 0;
  for (int i = 0; i < b.vertex_count(); ++i) {
    double w = 0;
    for (SparseRows::InnerIterator it(b.skinning_weights, i); it; ++it)
      if (below[it.col()]) w += it.value();
    const double d = (v.row(i) - b.v_template.row(i)).norm();
    if (w == 0) {
      EXPECT_LT(d, 1e-12) << "vertex " << i << " has no forearm/hand weight but moved";
    } else if (d > 1e-6) {
      ++moved;
      // Everything that moves is on the left arm, beyond the middle of the upper arm.
      EXPECT_GT(b.v_template(i, 0), 0.5 * (J(smpl_joint_index("left_shoulder"), 0) + J(elbow, 0))) << "vertex " << i;
    }
  }
  EXPECT_GT(moved, 200);
  // The hand really swings forward (+Z) by about the forearm length.
  const int lw = b.sites.at("lw");
  EXPECT_GT(v(lw, 2) - b.v_template(lw, 2), 0.2);
}

}  // namespace
}  // namespace imuposer
