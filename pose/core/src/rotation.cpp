#include "imuposer/core/rotation.h"

#include <algorithm>
#include <cmath>

namespace imuposer {

Eigen::Matrix3d axis_angle_to_matrix(const Eigen::Vector3d& aa) {
  const double theta2 = aa.squaredNorm();
  Eigen::Matrix3d K;
  K << 0, -aa.z(), aa.y(), aa.z(), 0, -aa.x(), -aa.y(), aa.x(), 0;
  double a, b;  // R = I + a K + b K², with K built from the unnormalized vector
  if (theta2 < 1e-16) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

Eigen::Vector3d matrix_to_axis_angle(const Eigen::Matrix3d& R) {
  const Eigen::Vector4d q = matrix_to_quaternion(R);
  const double s = q.tail<3>().norm();
  if (s < 1e-12) return 2.0 * q.tail<3>();  // small angle: 2 asin(s) ≈ 2 s
  const double angle = 2.0 * std::atan2(s, q[0]);
  return q.tail<3>() / s * angle;
}

Eigen::Vector4d matrix_to_quaternion(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);  // Shepperd's method in Eigen: stable for all rotations
  Eigen::Vector4d out(q.w(), q.x(), q.y(), q.z());
  out.normalize();
  if (out[0] < 0) out = -out;
  return out;
}

Eigen::Matrix3d quaternion_to_matrix(const Eigen::Vector4d& wxyz) {
  const Eigen::Quaterniond q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
  return q.normalized().toRotationMatrix();
}

Eigen::Matrix<double, 6, 1> matrix_to_6d(const Eigen::Matrix3d& R) {
  Eigen::Matrix<double, 6, 1> out;
  out << R.col(0), R.col(1);
  return out;
}

Eigen::Matrix3d sixd_to_matrix(const Eigen::Matrix<double, 6, 1>& sixd) {
  Eigen::Vector3d a = sixd.head<3>(), b = sixd.tail<3>();
  if (a.norm() < 1e-12) a = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d c0 = a.normalized();
  Eigen::Vector3d c1 = b - c0.dot(b) * c0;
  if (c1.norm() < 1e-12) {
    // b is parallel to a: take any direction orthogonal to c0.
    const Eigen::Vector3d helper = std::abs(c0.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    c1 = helper - c0.dot(helper) * c0;
  }
  c1.normalize();
  Eigen::Matrix3d R;
  R << c0, c1, c0.cross(c1);
  return R;
}

Eigen::Vector4d slerp(const Eigen::Vector4d& a, const Eigen::Vector4d& b, double t) {
  const Eigen::Quaterniond qa(a[0], a[1], a[2], a[3]), qb(b[0], b[1], b[2], b[3]);
  const Eigen::Quaterniond q = qa.normalized().slerp(t, qb.normalized());  // shortest arc
  Eigen::Vector4d out(q.w(), q.x(), q.y(), q.z());
  if (out[0] < 0) out = -out;
  return out;
}

Eigen::Matrix3d slerp(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double t) {
  return quaternion_to_matrix(slerp(matrix_to_quaternion(a), matrix_to_quaternion(b), t));
}

double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return matrix_to_axis_angle(a.transpose() * b).norm();
}

Eigen::Matrix3d rotation_between_directions(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(from, to);
  return q.toRotationMatrix();
}

bool is_rotation(const Eigen::Matrix3d& R, double tolerance) {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tolerance && R.determinant() > 0;
}

}  // namespace imuposer
