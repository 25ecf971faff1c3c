#include "imuposer/live/calibration.h"

#include <gtest/gtest.h>

#include <random>

namespace imuposer {
namespace {

Eigen::Matrix3d rot(double angle, Eigen::Vector3d axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

double degrees_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180 / M_PI;
}

// A still interval of a device held at orientation `s`: 30 samples within ±0.3° (sensor noise), some
// with the quaternion's sign flipped (q and −q are one rotation; devices send either).
std::vector<Eigen::Quaterniond> still(const Eigen::Matrix3d& s, std::mt19937& rng) {
  std::normal_distribution<double> n(0, 0.3 * M_PI / 180 / 1.7);
  std::vector<Eigen::Quaterniond> out;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Matrix3d noisy = s * rot(std::abs(n(rng)) * 1.7, Eigen::Vector3d(n(rng), n(rng), n(rng) + 1e-9));
    Eigen::Quaterniond q(noisy);
    if (i % 3 == 0) q.coeffs() *= -1;
    out.push_back(q);
  }
  return out;
}

// Synthetic devices: W the device world → model world, O the bone in the device frame; the device
// reports S = W⁻¹ G O⁻¹ for the bone's orientation G and a_dev = S⁻¹ W⁻¹ a for the acceleration a.
TEST(Calibration, ReferenceCalibrationRecoversBonesOfDevicesWornAlongThem) {
  std::mt19937 rng(3);
  const Eigen::Matrix3d W = rot(2.1, {0.3, 1, -0.2});
  const DeviceCalibration c = calibrate_reference(still(W.transpose(), rng));  // rest pose: G = I
  for (const double t : {0.0, 0.7, 1.9}) {
    const Eigen::Matrix3d G = rot(t, {1, 0.5, 0.2});
    const Eigen::Matrix3d S = W.transpose() * G;
    EXPECT_LT(degrees_between(c.bone_orientation(Eigen::Quaterniond(S)), G), 0.5) << t;
    const Eigen::Vector3d a(0.5, -9.0 * t, 2.0);
    const Eigen::Vector3d a_dev = S.transpose() * W.transpose() * a;
    EXPECT_LT((c.acceleration(Eigen::Quaterniond(S), a_dev) - a).norm(), 0.02 * a.norm() + 1e-6) << t;
  }
}

TEST(Calibration, TwoStepCalibrationRecoversBonesOfDevicesWornAnyWay) {
  std::mt19937 rng(5);
  const Eigen::Matrix3d W = rot(-1.2, {0.1, 1, 0.4}), O = rot(1.4, {1, -0.3, 0.8});
  // Lying flat, screen up, top forward: the device frame's axes in the model world.
  Eigen::Matrix3d D;
  D << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  const Eigen::Matrix3d S_lying = W.transpose() * D, S_worn = W.transpose() * O.transpose();  // worn in the rest pose
  const DeviceCalibration c = calibrate_two_step(still(S_lying, rng), D, still(S_worn, rng));
  for (const double t : {0.3, 1.1, 2.5}) {
    const Eigen::Matrix3d G = rot(t, {-0.4, 1, 0.3});
    const Eigen::Matrix3d S = W.transpose() * G * O.transpose();
    EXPECT_LT(degrees_between(c.bone_orientation(Eigen::Quaterniond(S)), G), 0.8) << t;
  }
  // The reference method is wrong for such a device: by up to the offset's angle.
  const DeviceCalibration r = calibrate_reference(still(S_worn, rng));
  const Eigen::Matrix3d G = rot(1.1, {-0.4, 1, 0.3});
  EXPECT_GT(degrees_between(r.bone_orientation(Eigen::Quaterniond(W.transpose() * G * O.transpose())), G), 10.0);
}

TEST(Calibration, MeanOrientationAlignsSignsAndReportsTheSpread) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()));
  Eigen::Quaterniond nb = b;
  nb.coeffs() *= -1;
  double spread = 0;
  const Eigen::Quaterniond m = mean_orientation({a, nb}, &spread);
  EXPECT_NEAR(m.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()))), 0, 1e-9);
  EXPECT_NEAR(spread, 0.1 * 180 / M_PI, 1e-6);
  EXPECT_THROW(mean_orientation({}), std::invalid_argument);
}

}  // namespace
}  // namespace imuposer
