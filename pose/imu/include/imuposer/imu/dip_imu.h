// DIP-IMU (Huang et al., SIGGRAPH Asia 2018): one Python 2 pickle per sequence, `imu_acc` (N, 17, 3)
// m/s², `imu_ori` (N, 17, 3, 3) sensor → world, `gt` (N, 72) SMPL axis-angle, 60 Hz, in folders s_01 … s_10.
// Read as the official IMUPoser/TransPose preprocessing does: sensors 7, 8, 9, 10, 0 (left/right lower
// arm, left/right upper leg, head) for lw, rw, lp, rp, h; NaN filled from neighbours (4 passes, each
// first from the previous frame, then from the next); 6 frames trimmed at each end; a sequence that
// still holds NaN is skipped. The recorded IMUs are kept (not re-synthesized).
#pragma once
#include <array>
#include <optional>
#include <string>

#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

inline constexpr double kDipFps = 60.0;
inline constexpr std::array<int, kLocationCount> kDipSensorOfLocation = {7, 8, 9, 10, 0};
inline constexpr int kDipSensorCount = 17, kDipTrimFrames = 6, kDipFillPasses = 4;

struct RecordedSequence {
  Motion motion;    // the ground-truth pose (no translation in DIP-IMU: zero), at the source rate
  ImuSequence imu;  // the five locations' recorded IMUs, same frames and rate
};

// Reads one sequence. Returns nullopt and sets `skipped` (why) when NaN remain after filling or too
// few frames are left; throws InputError naming the file and key for a file that is not in the layout.
std::optional<RecordedSequence> read_dip_imu_sequence(const std::string& path, std::string& skipped);

// The official fill: `pass` times, x[t] = x[t−1] where x[t] is NaN (t ≥ 1, all at once), then
// x[t] = x[t+1] where x[t] is NaN (t ≤ N−2); element-wise over `width` values per frame (row-major).
void fill_nan_from_neighbours(std::vector<double>& x, std::size_t frames, std::size_t width, int passes);

}  // namespace imuposer
