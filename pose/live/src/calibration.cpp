#include "imuposer/live/calibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace imuposer {

Eigen::Matrix3d DeviceCalibration::bone_orientation(const Eigen::Quaterniond& s) const {
  return world * s.toRotationMatrix() * offset;
}

Eigen::Vector3d DeviceCalibration::acceleration(const Eigen::Quaterniond& s, const Eigen::Vector3d& a) const {
  return world * (s * a);
}

Eigen::Quaterniond mean_orientation(const std::vector<Eigen::Quaterniond>& q, double* spread_deg) {
  if (q.empty()) throw std::invalid_argument("mean_orientation: no samples");
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (const Eigen::Quaterniond& x : q) {
    const Eigen::Vector4d v = x.normalized().coeffs();
    sum += v.dot(q.front().coeffs()) < 0 ? Eigen::Vector4d(-v) : v;  // q and −q are one rotation
  }
  Eigen::Quaterniond m;
  m.coeffs() = sum.normalized();
  if (spread_deg) {
    double worst = 0;
    for (const Eigen::Quaterniond& x : q) worst = std::max(worst, m.angularDistance(x.normalized()));
    *spread_deg = worst * 180 / M_PI;
  }
  return m;
}

DeviceCalibration calibrate_reference(const std::vector<Eigen::Quaterniond>& still) {
  DeviceCalibration c;
  c.world = mean_orientation(still).toRotationMatrix().transpose();
  return c;
}

DeviceCalibration calibrate_two_step(const std::vector<Eigen::Quaterniond>& lying,
                                     const Eigen::Matrix3d& lying_in_world, const std::vector<Eigen::Quaterniond>& worn,
                                     const Eigen::Matrix3d& pose_bone) {
  DeviceCalibration c;
  c.world = lying_in_world * mean_orientation(lying).toRotationMatrix().transpose();
  c.offset = mean_orientation(worn).toRotationMatrix().transpose() * c.world.transpose() * pose_bone;
  return c;
}

}  // namespace imuposer
