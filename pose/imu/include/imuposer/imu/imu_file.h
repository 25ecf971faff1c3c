// Recorded IMUs as a file (`predict --imu`, `dataset import`): an .npz with `acc` (N, 5, 3) free
// acceleration in m/s² and `ori` (N, 5, 9) or (N, 5, 3, 3) sensor → world rotations, row-major, for the
// locations lw, rw, lp, rp, h in that order, in one world frame (Y up); `fps` (scalar, optional: 25).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "imuposer/imu/imu_synthesis.h"

namespace imuposer {

// Throws InputError naming the file and key for a missing key, a wrong shape, NaN or a bad rate.
ImuSequence read_imu_file(const std::string& path);

// Where one location's values sit in a row-major array of recorded IMU data: frame t, site s, component
// c at t·stride + offset + s·width + c (width 3 for accelerations, 9 for row-major orientations).
struct ImuArrayLayout {
  std::size_t stride = 0, offset = 0;
};
// Recorded IMU arrays → an ImuSequence of `frames` frames at `fps`, location l taken from site `site[l]`.
// Orientations must be rotations within 0.05 (float32 device data is within ~1e-6; the bound catches
// zeros, scalings and reflections): InputError "ORI_WHAT: frame T, LOC: not a rotation matrix"
// otherwise; accelerations at most kMaxRecordedAcceleration in each axis ("ACC_WHAT: frame T, LOC: …"):
// beyond it no phone sensor reads, and float32 training shards would overflow.
inline constexpr double kMaxRecordedAcceleration = 2000.0;  // m/s², ≈ 200 g
ImuSequence imus_from_arrays(const std::vector<double>& acc, ImuArrayLayout acc_layout, const std::vector<double>& ori,
                             ImuArrayLayout ori_layout, const std::array<int, kLocationCount>& site, std::size_t frames,
                             double fps, const std::string& acc_what, const std::string& ori_what);
inline constexpr std::array<int, kLocationCount> kSitesInOrder = {0, 1, 2, 3, 4};
// Writes atomically (float64, `ori` as (N, 5, 9)).
void write_imu_file(const ImuSequence& imu, const std::string& path);

// `imu` at `fps`: resampled when its rate differs (a single frame is kept as it is).
ImuSequence imus_at_rate(const ImuSequence& imu, double fps);
// The frame count imus_at_rate would give, without resampling (the resample grid's count).
int frames_at_rate(const ImuSequence& imu, double fps);
// InputError "WHAT: GOT frames at FPS Hz, its motion WANT (not the same recording?)" unless they agree.
void check_recorded_frames(int got, int want, double fps, const std::string& what);

// The recorded IMUs of the motion file `clip` (below `motions_dir`): the IMU file at the same relative
// path below `imu_dir`, resampled to `fps`; it must then have `frames` frames (its motion's count at
// `fps`). Throws InputError naming the IMU file when it is missing, unreadable or of another length.
ImuSequence read_recorded_imus(const std::string& imu_dir, const std::string& motions_dir, const std::string& clip,
                               double fps, int frames);

// Turns every acceleration, orientation and site position about the vertical (Y) by `radians` (world ← world), as
// rotate_heading turns a motion: recorded IMUs follow their motion's turn.
void turn_imus(ImuSequence& imu, double radians);

// Resamples to `fps` on the time grid motions use (resample_grid.h): linear acceleration and site
// positions (when present), slerped orientation. Throws InputError for fps ≤ 0 or fewer than 2 frames.
ImuSequence resample_imus(const ImuSequence& imu, double fps);

}  // namespace imuposer
