#include "imuposer/pose/amass_frame.h"

#include <cmath>

#include "imuposer/pose/error.h"
#include "imuposer/pose/npz.h"
#include "imuposer/pose/rotation.h"
#include "imuposer/pose/smpl_skeleton.h"

namespace imuposer {
namespace {

const NpyArray& poses_of(const NpzArchive& a, const std::string& path) {
  const NpyArray& p = npz_get(a, "poses", path);
  if (p.shape.size() != 2 || (p.shape[1] != 72 && p.shape[1] != 156))
    throw InputError(path + ":poses: expected shape (N, 72) or (N, 156)");
  return p;
}

}  // namespace

long amass_frame_count(const std::string& path) {
  const NpzArchive a = read_npz(path);
  return static_cast<long>(poses_of(a, path).shape[0]);
}

Pose read_amass_frame(const std::string& path, long frame) {
  const NpzArchive a = read_npz(path);
  const NpyArray& p = poses_of(a, path);
  const long n = static_cast<long>(p.shape[0]);
  if (frame < 0 || frame >= n)
    throw InputError(path + ": frame " + std::to_string(frame) + " out of range (the motion has " + std::to_string(n) + " frames)");
  const std::vector<double> all = p.to_doubles();
  const long width = static_cast<long>(p.shape[1]);
  const double* row = all.data() + frame * width;
  Pose pose = identity_pose(kSmplJointCount);
  for (int j = 0; j < kSmplJointCount; ++j) {
    const int src = width == 72 || j < 22 ? j : (j == 22 ? 22 : 37);
    const Eigen::Vector3d aa(row[3 * src], row[3 * src + 1], row[3 * src + 2]);
    if (!aa.allFinite()) throw InputError(path + ":poses: frame " + std::to_string(frame) + " holds NaN or infinite values");
    pose.rotations[j] = axis_angle_to_matrix(aa);
  }
  if (a.count("trans")) {
    const NpyArray& t = npz_get(a, "trans", path);
    if (t.shape.size() != 2 || t.shape[1] != 3 || t.shape[0] != n) throw InputError(path + ":trans: expected shape (N, 3) matching poses");
    const std::vector<double> tr = t.to_doubles();
    pose.translation = Eigen::Vector3d(tr[3 * frame], tr[3 * frame + 1], tr[3 * frame + 2]);
    if (!pose.translation.allFinite()) throw InputError(path + ":trans: frame " + std::to_string(frame) + " holds NaN");
  }
  return pose;
}

}  // namespace imuposer
