// A motion: T frames of SMPL's 24 local joint rotations plus root translation, at a frame rate.
// Metres, seconds, radians; Y up (SMPL's frame).
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "imuposer/body/pose.h"
#include "imuposer/core/npz.h"

namespace imuposer {

struct Motion {
  double fps = 0;
  std::vector<Pose> frames;  // each with 24 rotations
  Eigen::VectorXd betas;     // body shape (may be empty)

  int frame_count() const { return static_cast<int>(frames.size()); }
  double seconds() const { return fps > 0 && !frames.empty() ? (frames.size() - 1) / fps : 0.0; }
};

// The frame rates motions may have: outside this range a file is taken as wrong (a rate of 0.001 Hz
// would run for minutes and 1e300 would overflow every time step).
constexpr double kMinFrameRate = 1.0, kMaxFrameRate = 1000.0;

// InputError "WHAT: frame rate F Hz is outside 1–1000 Hz" unless fps is in [kMinFrameRate, kMaxFrameRate].
void check_frame_rate(double fps, const std::string& what);

// AMASS-schema .npz: `poses` (N, 72) SMPL or (N, 156) SMPL-H axis-angle (SMPL-H keeps joints 0–21 and
// takes hand joints 22 and 37 for slots 22 and 23, as the official IMUPoser code does), `trans` (N, 3,
// optional: zeros), `mocap_framerate` (scalar; `mocap_frame_rate` accepted), `betas` (optional).
// Throws InputError naming the file and key for a missing key, wrong shape, NaN, a frame rate outside
// check_frame_rate's range, or no frames.
Motion read_amass_motion(const std::string& path);
// The same from an archive in memory (e.g. an embedded file); `what` names it in errors.
Motion amass_motion_from_archive(const NpzArchive& archive, const std::string& what);
// Writes `poses` (N, 72), `trans`, `betas`, `mocap_framerate` atomically; float64, or with `float32`
// the arrays as float32 (half the bytes; axis-angle to ~1e-7 rad, translation to ~0.1 µm per metre).
void write_amass_motion(const Motion& motion, const std::string& path, bool float32 = false);

// Every AMASS-schema motion (`.npz`) below `dir`, recursively, in sorted order (so runs are
// reproducible). InputError "DIR: no such folder" / "DIR: no .npz motions found".
std::vector<std::string> list_motions(const std::string& dir);

// Resamples to `fps` by quaternion slerp of every joint rotation and linear interpolation of the
// translation, over the same time span (the official code interpolates matrices element-wise,
// which leaves non-rotations between samples). Throws InputError for fps ≤ 0.
Motion resample(const Motion& motion, double fps);

}  // namespace imuposer
