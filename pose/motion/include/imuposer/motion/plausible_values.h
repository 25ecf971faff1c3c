// The one set of checks every reader of poses, betas and translations from other people's files applies
// (motion .npz, DIP-IMU, the IMUPoser dataset, the official preprocessing's .pt files, prediction files):
// finite, and within what a body can be. A value past these bounds is a corrupt or hostile file, not a
// pose: 1e300 as an axis-angle overflows to a NaN rotation, 1e10 wraps into an arbitrary one.
#pragma once
#include <Eigen/Core>

#include <cmath>
#include <span>
#include <string>

namespace imuposer {

// |axis-angle| in radians: SMPL fits stay below π, unwrapped optimizer output a little above; two full
// turns is beyond any of them.
inline constexpr double kMaxAxisAngleRad = 4 * M_PI;
// Shape coefficients: SMPL's are in standard deviations of its training bodies (±5 is already extreme);
// SMPL-X/SMPL+H ship at most 300 (the official processed sets cap there too).
inline constexpr double kMaxAbsBeta = 100;
inline constexpr std::size_t kMaxBetas = 300;
inline constexpr double kMaxTranslationM = 1e4;  // 10 km from the origin: any capture volume

// Axis-angle `aa` → a rotation matrix; InputError "WHAT: frame F, joint J: …" when it is not finite or
// longer than kMaxAxisAngleRad.
Eigen::Matrix3d checked_axis_angle(const Eigen::Vector3d& aa, const std::string& what, long frame, int joint);
// Betas: 1 to kMaxBetas finite values within ±kMaxAbsBeta (none at all is allowed: an empty vector).
Eigen::VectorXd checked_betas(std::span<const double> betas, const std::string& what);
// A root translation (metres): finite and within kMaxTranslationM.
void check_translation(const Eigen::Vector3d& t, const std::string& what, long frame);

}  // namespace imuposer
