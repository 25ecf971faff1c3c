#include "imuposer/body/forward_kinematics.h"

#include <gtest/gtest.h>

#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

TEST(ForwardKinematics, IdentityPoseReturnsRestJointsShifted) {
  const BodyModel b = test::chain_body();
  Pose p = identity_pose(3);
  p.translation = Eigen::Vector3d(0, 0, 5);
  GlobalPose g;
  forward_kinematics(b.parents, b.rest_joints(), p, g);
  Vertices want(3, 3);
  want << 0, 0, 5, 1, 0, 5, 2, 0, 5;
  EXPECT_TRUE(g.joints.isApprox(want, 1e-12));
  for (const auto& R : g.rotations) EXPECT_TRUE(R.isIdentity(1e-15));
}

TEST(ForwardKinematics, MatchesHandComputedChain) {
  // Root turns 90° about z, the middle joint another 90°: the chain folds back on itself.
  const BodyModel b = test::chain_body();
  Pose p = identity_pose(3);
  p.rotations[0] = axis_angle_to_matrix(Eigen::Vector3d(0, 0, M_PI / 2));
  p.rotations[1] = axis_angle_to_matrix(Eigen::Vector3d(0, 0, M_PI / 2));
  GlobalPose g;
  forward_kinematics(b.parents, b.rest_joints(), p, g);
  // joint 1 = R0 (1,0,0) = (0,1,0); joint 2 = joint 1 + R0 R1 (1,0,0) = (0,1,0) + (−1,0,0).
  EXPECT_TRUE(g.joints.row(1).isApprox(Eigen::RowVector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(g.joints.row(2).isApprox(Eigen::RowVector3d(-1, 1, 0), 1e-12));
  EXPECT_TRUE(g.rotations[2].isApprox(axis_angle_to_matrix(Eigen::Vector3d(0, 0, M_PI)), 1e-12));
}

TEST(ForwardKinematics, RejectsWrongRotationCount) {
  const BodyModel b = test::chain_body();
  GlobalPose g;
  EXPECT_THROW(forward_kinematics(b.parents, b.rest_joints(), identity_pose(2), g), std::invalid_argument);
}

}  // namespace
}  // namespace imuposer
