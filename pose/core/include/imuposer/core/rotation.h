// Rotation conversions. Conventions: right-handed, column vectors (v' = R v); quaternions are
// (w, x, y, z) with w ≥ 0 after normalization; axis-angle is a 3-vector axis × angle (radians);
// 6D is the first two columns of the matrix, stacked (c0x c0y c0z c1x c1y c1z), as in TransPose/IMUPoser.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace imuposer {

// Rodrigues' formula; exact to machine precision for small angles (series below 1e-8 rad).
Eigen::Matrix3d axis_angle_to_matrix(const Eigen::Vector3d& axis_angle);
// True when R is a proper rotation within `tolerance`: |RᵀR − I| ≤ tolerance element-wise, det R > 0.
bool is_rotation(const Eigen::Matrix3d& R, double tolerance);
// Inverse of the above; angle in [0, π]; stable near 0 and π.
Eigen::Vector3d matrix_to_axis_angle(const Eigen::Matrix3d& R);

Eigen::Vector4d matrix_to_quaternion(const Eigen::Matrix3d& R);     // (w, x, y, z), w ≥ 0
Eigen::Matrix3d quaternion_to_matrix(const Eigen::Vector4d& wxyz);  // normalizes first

// First two columns of R.
Eigen::Matrix<double, 6, 1> matrix_to_6d(const Eigen::Matrix3d& R);
// Gram–Schmidt: c0 = normalize(a), c1 = normalize(b − (c0·b) c0), c2 = c0 × c1. Degenerate input
// (a ≈ 0 or b ∥ a) returns a valid rotation closest to what is given.
Eigen::Matrix3d sixd_to_matrix(const Eigen::Matrix<double, 6, 1>& sixd);

// Spherical interpolation along the shortest arc; t in [0, 1].
Eigen::Matrix3d slerp(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double t);
Eigen::Vector4d slerp(const Eigen::Vector4d& a_wxyz, const Eigen::Vector4d& b_wxyz, double t);

// Geodesic angle between two rotations (radians, [0, π]).
double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// The smallest rotation taking unit direction `from` to unit direction `to`.
Eigen::Matrix3d rotation_between_directions(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace imuposer
