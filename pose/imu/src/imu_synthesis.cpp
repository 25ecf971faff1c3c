#include "imuposer/imu/imu_synthesis.h"

#include <algorithm>
#include <cmath>

#include "imuposer/body/skinning.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/motion/resample_grid.h"

namespace imuposer {
namespace {}  // namespace

Track resample_linear(const Track& input, double in_fps, double out_fps) {
  // Downsampling first averages over one output period (a box low-pass), so content above the new
  // Nyquist rate — sensor and optical noise amplified by differentiation — does not alias in.
  const int box = out_fps < in_fps ? static_cast<int>(std::lround(in_fps / out_fps)) | 1 : 1;
  const Track v = box > 1 ? moving_average(input, box) : input;
  const long n = v.rows();
  if (n == 0) return v;
  const long m = resampled_count(n, in_fps, out_fps);
  Track out(m, 3);
  for (long i = 0; i < m; ++i) {
    const auto [k, u] = source_position(i, in_fps, out_fps, n);
    const long k1 = std::min(k + 1, n - 1);
    out.row(i) = (1 - u) * v.row(k) + u * v.row(k1);
  }
  return out;
}

Track moving_average(const Track& v, int window) {
  const long n = v.rows();
  const long half = window / 2;
  Track out(n, 3);
  for (long i = 0; i < n; ++i) {
    const long h = std::min({half, i, n - 1 - i});
    out.row(i) = v.middleRows(i - h, 2 * h + 1).colwise().mean();
  }
  return out;
}

Track synthetic_acceleration(const Track& p, double in_fps, double out_fps, int smoothing) {
  const long n = p.rows();
  if (n < 3) throw InputError("acceleration needs at least 3 samples (got " + std::to_string(n) + ")");
  Track a(n, 3);
  for (long t = 1; t + 1 < n; ++t) a.row(t) = (p.row(t - 1) - 2 * p.row(t) + p.row(t + 1)) * (in_fps * in_fps);
  a.row(0) = a.row(1);
  a.row(n - 1) = a.row(n - 2);
  return moving_average(resample_linear(a, in_fps, out_fps), smoothing);
}

ImuSequence synthesize_imus(const BodyModel& body, const Motion& motion, double out_fps, int smoothing) {
  if (motion.frame_count() < 3)
    throw InputError("IMU synthesis needs at least 3 frames (the motion has " + std::to_string(motion.frame_count()) +
                     ")");
  if (body.joint_count() != kSmplJointCount) throw InputError("IMU synthesis needs a body with SMPL's 24 joints");
  std::vector<int> ids;
  for (int l = 0; l < kLocationCount; ++l) {
    const auto it = body.sites.find(kLocationNames[l]);
    if (it == body.sites.end()) throw InputError("the body names no IMU site '" + std::string(kLocationNames[l]) + "'");
    ids.push_back(it->second);
  }
  const SubsetSkinner skinner(body, ids, motion.betas);
  const long n = motion.frame_count();
  std::array<Track, kLocationCount> pos;
  for (auto& t : pos) t.resize(n, 3);
  std::vector<std::array<Eigen::Matrix3d, kLocationCount>> ori_src(static_cast<std::size_t>(n));
  Vertices sites;
  GlobalPose g;
  for (long f = 0; f < n; ++f) {
    skinner.skin(motion.frames[f], sites, g);
    for (int l = 0; l < kLocationCount; ++l) {
      pos[l].row(f) = sites.row(l);
      ori_src[f][l] = g.rotations[kSiteOrientationJoints[l]];
    }
  }
  ImuSequence out;
  out.fps = out_fps;
  std::array<Track, kLocationCount> acc;
  for (int l = 0; l < kLocationCount; ++l) acc[l] = synthetic_acceleration(pos[l], motion.fps, out_fps, smoothing);
  const long m = acc[0].rows();
  out.acceleration.resize(static_cast<std::size_t>(m));
  out.orientation.resize(static_cast<std::size_t>(m));
  out.position.resize(static_cast<std::size_t>(m));
  for (long i = 0; i < m; ++i) {
    const auto [k, u] = source_position(i, motion.fps, out_fps, n);
    const long k1 = std::min(k + 1, n - 1);
    for (int l = 0; l < kLocationCount; ++l) {
      out.acceleration[i][l] = acc[l].row(i).transpose();
      out.orientation[i][l] = u == 0 ? ori_src[k][l] : slerp(ori_src[k][l], ori_src[k1][l], u);
      out.position[i][l] = ((1 - u) * pos[l].row(k) + u * pos[l].row(k1)).transpose();
    }
  }
  return out;
}

}  // namespace imuposer
