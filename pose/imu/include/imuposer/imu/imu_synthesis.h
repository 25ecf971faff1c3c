// Virtual IMUs: what a phone, watch or earbuds at the body's sites would measure, synthesized from
// motion. Conventions (IMUPoser's): acceleration is the second difference of the site positions at
// the source rate (free acceleration: no gravity), resampled to the output rate, then a centred
// moving average; orientation is the global rotation of the site's bone (SMPL joints 18, 19, 1, 2,
// 15 for lw, rw, lp, rp, h); one global frame (the motion's world, Y up). The ÷30 input scaling
// belongs to the pose model, not here.
#pragma once
#include <Eigen/Core>

#include <array>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

using Track = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // T × 3 samples

// Linear interpolation of a uniformly sampled track from `in_fps` to `out_fps` over the same span;
// when downsampling, a centred box average over one output period (rounded to an odd sample count)
// comes first, so that noise above the new Nyquist rate does not alias in.
Track resample_linear(const Track& values, double in_fps, double out_fps);
// Centred moving average over `window` samples (odd); near the ends the window shrinks symmetrically.
Track moving_average(const Track& values, int window);
// Free acceleration of a point track (metres at `in_fps`) → m/s² at `out_fps`: second difference
// (ends repeat their neighbour), resample_linear, moving_average(`smoothing`). Needs ≥ 3 samples.
Track synthetic_acceleration(const Track& positions, double in_fps, double out_fps, int smoothing = 5);

struct ImuSequence {
  double fps = 0;
  // Per frame and location (lw, rw, lp, rp, h): free acceleration (m/s², world) and orientation
  // (sensor/bone frame → world).
  std::vector<std::array<Eigen::Vector3d, kLocationCount>> acceleration;
  std::vector<std::array<Eigen::Matrix3d, kLocationCount>> orientation;
  // The sites' positions (m, world; the motion's frames interpolated linearly): where each device is,
  // e.g. for the UWB range between a watch and a phone. Filled by synthesize_imus; empty for IMUs read
  // from a recording.
  std::vector<std::array<Eigen::Vector3d, kLocationCount>> position;
  int frame_count() const { return static_cast<int>(acceleration.size()); }
};

// Synthesizes the five locations' IMUs for `motion` on `body` (which must name sites lw rw lp rp h
// and have SMPL's 24 joints), at `out_fps`. Only the site vertices are skinned. Throws InputError
// for fewer than 3 frames or a missing site.
ImuSequence synthesize_imus(const BodyModel& body, const Motion& motion, double out_fps = 25.0, int smoothing = 5);

}  // namespace imuposer
