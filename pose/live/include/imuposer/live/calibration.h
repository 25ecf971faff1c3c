// Calibration of one device: from its own frames (the OS's world frame, the device's body frame) to
// the model's — the bone's global orientation and the free acceleration in the model's world (Y up,
// the body facing +Z), which is what training synthesizes (imu/imu_synthesis.h).
//
// A device reports S(t) (device frame → device world) and a(t) (device frame). With W the device world
// → model world rotation and O the bone frame as seen in the device frame, the bone's orientation is
// G = W S O and the acceleration in the model's world W S a. Two ways to find W and O:
//   reference (the official receiver's): the user stands still in the rest pose facing forward; the
//     mean orientation S₀ over that interval becomes the identity — W = S₀⁻¹, O = I. Right when the
//     device's axes lie along the bone's (as the official app asks devices to be worn).
//   two-step (TransPose-style): first the device lies in a known orientation D (device frame → model
//     world; e.g. flat, screen up, its top pointing forward): W = D S₁⁻¹; then it is worn and the body
//     holds a known pose with bone orientation P (the rest pose: identity): O = S₂⁻¹ W⁻¹ P. Right for any
//     way a device is worn.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace imuposer {

struct DeviceCalibration {
  Eigen::Matrix3d world = Eigen::Matrix3d::Identity();                  // W: device world → model world
  Eigen::Matrix3d offset = Eigen::Matrix3d::Identity();                 // O: the bone's frame in the device's
  Eigen::Matrix3d bone_orientation(const Eigen::Quaterniond& s) const;  // W S O
  Eigen::Vector3d acceleration(const Eigen::Quaterniond& s, const Eigen::Vector3d& a) const;  // W S a
};

// The mean of unit quaternions (each sign-aligned to the first, summed, normalized): a still interval's
// orientation. Throws std::invalid_argument for none. `spread_deg` (optional) gets the largest angle of
// a sample from the mean — what says whether the interval was still.
Eigen::Quaterniond mean_orientation(const std::vector<Eigen::Quaterniond>& q, double* spread_deg = nullptr);

DeviceCalibration calibrate_reference(const std::vector<Eigen::Quaterniond>& still);
DeviceCalibration calibrate_two_step(const std::vector<Eigen::Quaterniond>& lying,
                                     const Eigen::Matrix3d& lying_in_world, const std::vector<Eigen::Quaterniond>& worn,
                                     const Eigen::Matrix3d& pose_bone = Eigen::Matrix3d::Identity());

}  // namespace imuposer
