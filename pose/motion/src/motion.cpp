#include "imuposer/motion/motion.h"
#include "imuposer/motion/plausible_values.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/npz.h"
#include "imuposer/core/rotation.h"
#include "imuposer/motion/resample_grid.h"

namespace imuposer {

void check_frame_rate(double fps, const std::string& what) {
  if (!(fps >= kMinFrameRate && fps <= kMaxFrameRate)) {
    char b[64];
    std::snprintf(b, sizeof b, "%g", fps);
    throw InputError(what + ": frame rate " + b + " Hz is outside " + std::to_string(static_cast<int>(kMinFrameRate)) +
                     "–" + std::to_string(static_cast<int>(kMaxFrameRate)) + " Hz");
  }
}

std::vector<std::string> list_motions(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": no such folder");
  std::vector<std::string> files;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && lower_extension(it->path()) == ".npz") files.push_back(it->path().string());
  if (ec) throw InputError(dir + ": cannot list (" + ec.message() + ")");
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir + ": no .npz motions found");
  return files;
}

Motion read_amass_motion(const std::string& path) {
  return amass_motion_from_archive(read_npz(path), path);
}

Motion amass_motion_from_archive(const NpzArchive& a, const std::string& path) {
  const NpyArray& p = npz_get(a, "poses", path);
  if (p.shape.size() != 2 || (p.shape[1] != 72 && p.shape[1] != 156))
    throw InputError(path + ":poses: expected shape (N, 72) or (N, 156)");
  const long n = static_cast<long>(p.shape[0]);
  if (n < 1) throw InputError(path + ":poses: no frames");
  Motion m;
  const char* rate_key = a.count("mocap_framerate") ? "mocap_framerate" : "mocap_frame_rate";
  const NpyArray& rate = npz_get(a, rate_key, path);
  if (rate.size() != 1) throw InputError(path + ":" + rate_key + ": expected a scalar");
  m.fps = rate.to_doubles()[0];
  check_frame_rate(m.fps, path + ":" + rate_key);
  std::vector<double> trans(static_cast<std::size_t>(3 * n), 0.0);
  if (a.count("trans")) {
    const NpyArray& t = npz_get(a, "trans", path);
    if (t.shape.size() != 2 || t.shape[1] != 3 || t.shape[0] != n)
      throw InputError(path + ":trans: expected shape (N, 3) matching poses");
    trans = t.to_doubles();
  }
  const std::vector<double> all = p.to_doubles();
  const long width = static_cast<long>(p.shape[1]);
  m.frames.resize(static_cast<std::size_t>(n));
  for (long f = 0; f < n; ++f) {
    const double* row = all.data() + f * width;
    Pose& pose = m.frames[f];
    pose = identity_pose(kSmplJointCount);
    for (int j = 0; j < kSmplJointCount; ++j) {
      const int src = width == 72 ? j : smplh_joint_of_smpl_slot(j);
      const Eigen::Vector3d aa(row[3 * src], row[3 * src + 1], row[3 * src + 2]);
      pose.rotations[j] = checked_axis_angle(aa, path + ":poses", f, j);
    }
    pose.translation = Eigen::Vector3d(trans[3 * f], trans[3 * f + 1], trans[3 * f + 2]);
    check_translation(pose.translation, path + ":trans", f);
  }
  if (a.count("betas")) {
    const NpyArray& betas = npz_get(a, "betas", path);
    if (betas.size() > static_cast<std::int64_t>(kMaxBetas))  // before widening
      throw InputError(path + ":betas: " + std::to_string(betas.size()) + " betas (at most " +
                       std::to_string(kMaxBetas) + ")");
    const std::vector<double> b = betas.to_doubles();
    m.betas = checked_betas(b, path + ":betas");
  }
  return m;
}

void write_amass_motion(const Motion& m, const std::string& path, bool float32) {
  const long n = m.frame_count();
  std::vector<double> poses(static_cast<std::size_t>(72 * n)), trans(static_cast<std::size_t>(3 * n));
  for (long f = 0; f < n; ++f) {
    for (int j = 0; j < kSmplJointCount; ++j) {
      const Eigen::Vector3d aa = matrix_to_axis_angle(m.frames[f].rotations[j]);
      for (int c = 0; c < 3; ++c) poses[72 * f + 3 * j + c] = aa[c];
    }
    for (int c = 0; c < 3; ++c) trans[3 * f + c] = m.frames[f].translation[c];
  }
  auto array = [float32](const std::vector<double>& v, std::vector<std::int64_t> shape) {
    if (!float32) return NpyArray::from_doubles(v, std::move(shape));
    const std::vector<float> f(v.begin(), v.end());
    return NpyArray::from_floats(f, std::move(shape));
  };
  NpzArchive a;
  a["poses"] = array(poses, {n, 72});
  a["trans"] = array(trans, {n, 3});
  a["betas"] = array(std::vector<double>(m.betas.data(), m.betas.data() + m.betas.size()), {m.betas.size()});
  a["mocap_framerate"] = NpyArray::from_doubles(std::vector<double>{m.fps}, {});
  write_npz(path, a);
}

Motion resample(const Motion& m, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw InputError("resample: target frame rate must be positive");
  Motion out;
  out.fps = fps;
  out.betas = m.betas;
  if (m.frames.empty()) return out;
  const long n = resampled_count(m.frame_count(), m.fps, fps);
  out.frames.resize(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const auto [k, u] = source_position(i, m.fps, fps, m.frame_count());
    const long k1 = std::min<long>(k + 1, m.frame_count() - 1);
    const Pose& a = m.frames[k];
    const Pose& b = m.frames[k1];
    Pose& p = out.frames[i];
    p.rotations.resize(a.rotations.size());
    for (std::size_t j = 0; j < a.rotations.size(); ++j)
      p.rotations[j] = u == 0 ? a.rotations[j] : slerp(a.rotations[j], b.rotations[j], u);
    p.translation = (1 - u) * a.translation + u * b.translation;
  }
  return out;
}

}  // namespace imuposer
