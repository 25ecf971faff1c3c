#include "imuposer/core/rotation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace imuposer {
namespace {

constexpr double kTol = 1e-12;

TEST(Rotation, AxisAngleMatchesHandComputedCases) {
  const Eigen::Matrix3d Rz = axis_angle_to_matrix(Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_TRUE((Rz * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), kTol));
  const Eigen::Matrix3d Rx = axis_angle_to_matrix(Eigen::Vector3d(M_PI / 2, 0, 0));
  EXPECT_TRUE((Rx * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), kTol));
  EXPECT_TRUE(axis_angle_to_matrix(Eigen::Vector3d::Zero()).isIdentity(0));
}

TEST(Rotation, AxisAngleRoundTripsIncludingSmallAndNearPi) {
  for (const Eigen::Vector3d& aa :
       {Eigen::Vector3d(0.3, -0.2, 0.9), Eigen::Vector3d(1e-9, 2e-9, -1e-9), Eigen::Vector3d(0, M_PI - 1e-7, 0),
        Eigen::Vector3d(Eigen::Vector3d(2.0, 1.0, -0.5).normalized() * 3.0)}) {
    const Eigen::Vector3d back = matrix_to_axis_angle(axis_angle_to_matrix(aa));
    EXPECT_LT((back - aa).norm(), 1e-9) << aa.transpose();
  }
}

TEST(Rotation, QuaternionRoundTripAndConvention) {
  const Eigen::Matrix3d R = axis_angle_to_matrix(Eigen::Vector3d(0.4, 0.1, -0.7));
  const Eigen::Vector4d q = matrix_to_quaternion(R);
  EXPECT_GE(q[0], 0.0);
  EXPECT_NEAR(q.norm(), 1.0, kTol);
  EXPECT_TRUE(quaternion_to_matrix(q).isApprox(R, kTol));
  // 90° about z is (cos 45°, 0, 0, sin 45°) in (w, x, y, z).
  const Eigen::Vector4d qz = matrix_to_quaternion(axis_angle_to_matrix(Eigen::Vector3d(0, 0, M_PI / 2)));
  EXPECT_TRUE(qz.isApprox(Eigen::Vector4d(std::sqrt(0.5), 0, 0, std::sqrt(0.5)), kTol));
}

TEST(Rotation, SixDIsTheFirstTwoColumnsAndGramSchmidtRecoversTheMatrix) {
  const Eigen::Matrix3d R = axis_angle_to_matrix(Eigen::Vector3d(-0.5, 1.2, 0.3));
  const auto six = matrix_to_6d(R);
  EXPECT_TRUE(six.head<3>().isApprox(R.col(0), 0));
  EXPECT_TRUE(six.tail<3>().isApprox(R.col(1), 0));
  EXPECT_TRUE(sixd_to_matrix(six).isApprox(R, kTol));
  // Scaled, non-orthogonal input still gives the nearest Gram–Schmidt rotation.
  Eigen::Matrix<double, 6, 1> noisy;
  noisy << 2.0, 0, 0, 0.3, 5.0, 0;
  const Eigen::Matrix3d G = sixd_to_matrix(noisy);
  EXPECT_TRUE(G.isApprox(Eigen::Matrix3d::Identity(), kTol));
  Eigen::Matrix<double, 6, 1> degenerate;
  degenerate << 0, 0, 0, 0, 0, 0;
  const Eigen::Matrix3d D = sixd_to_matrix(degenerate);
  EXPECT_NEAR(D.determinant(), 1.0, kTol);
  EXPECT_TRUE((D.transpose() * D).isIdentity(kTol));
}

TEST(Rotation, SlerpFollowsTheShortestArc) {
  const Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d b = axis_angle_to_matrix(Eigen::Vector3d(0, 0, 1.0));
  EXPECT_TRUE(slerp(a, b, 0.5).isApprox(axis_angle_to_matrix(Eigen::Vector3d(0, 0, 0.5)), kTol));
  EXPECT_TRUE(slerp(a, b, 0.0).isApprox(a, kTol));
  EXPECT_TRUE(slerp(a, b, 1.0).isApprox(b, kTol));
  // q and −q are the same rotation: interpolation must not take the long way round.
  const Eigen::Vector4d qa(1, 0, 0, 0), qb = -matrix_to_quaternion(b);
  EXPECT_TRUE(
      quaternion_to_matrix(slerp(qa, qb, 0.5)).isApprox(axis_angle_to_matrix(Eigen::Vector3d(0, 0, 0.5)), kTol));
  EXPECT_NEAR(rotation_angle_between(a, b), 1.0, kTol);
}

TEST(Rotation, RotationBetweenDirections) {
  const Eigen::Vector3d from = Eigen::Vector3d(1, 1, 0).normalized(), to = Eigen::Vector3d(0, 0, 1);
  EXPECT_TRUE((rotation_between_directions(from, to) * from).isApprox(to, kTol));
}

}  // namespace
}  // namespace imuposer
