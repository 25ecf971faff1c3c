#include "imuposer/imu/imu_file.h"

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "imuposer/core/error.h"
#include "imuposer/core/npz.h"
#include "imuposer/core/rotation.h"
#include "imuposer/motion/motion.h"
#include "imuposer/motion/resample_grid.h"

namespace imuposer {

ImuSequence read_recorded_imus(const std::string& imu_dir, const std::string& motions_dir, const std::string& clip,
                               double fps, int frames) {
  namespace fs = std::filesystem;
  const fs::path path = fs::path(imu_dir) / fs::path(clip).lexically_relative(motions_dir);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(path.string() + ": no recorded IMUs for " + clip + " (--imu mirrors --motions' layout)");
  ImuSequence imu = imus_at_rate(read_imu_file(path.string()), fps);
  check_recorded_frames(imu.frame_count(), frames, fps, path.string());
  return imu;
}

ImuSequence imus_at_rate(const ImuSequence& imu, double fps) {
  return imu.frame_count() >= 2 && std::abs(imu.fps - fps) > 1e-9 ? resample_imus(imu, fps) : imu;
}

int frames_at_rate(const ImuSequence& imu, double fps) {
  return imu.frame_count() >= 2 && std::abs(imu.fps - fps) > 1e-9
             ? static_cast<int>(resampled_count(imu.frame_count(), imu.fps, fps))
             : imu.frame_count();
}

void check_recorded_frames(int got, int want, double fps, const std::string& what) {
  if (got == want) return;
  std::ostringstream hz;
  hz << fps;
  throw InputError(what + ": " + std::to_string(got) + " frames at " + hz.str() + " Hz, its motion " +
                   std::to_string(want) + " (not the same recording?)");
}

void turn_imus(ImuSequence& imu, double radians) {
  const Eigen::Matrix3d R = axis_angle_to_matrix(Eigen::Vector3d(0, radians, 0));
  for (int f = 0; f < imu.frame_count(); ++f)
    for (int l = 0; l < kLocationCount; ++l) {
      imu.acceleration[f][l] = R * imu.acceleration[f][l];
      imu.orientation[f][l] = R * imu.orientation[f][l];
      if (!imu.position.empty()) imu.position[f][l] = R * imu.position[f][l];
    }
}

ImuSequence imus_from_arrays(const std::vector<double>& acc, ImuArrayLayout acc_layout, const std::vector<double>& ori,
                             ImuArrayLayout ori_layout, const std::array<int, kLocationCount>& site, std::size_t frames,
                             double fps, const std::string& acc_what, const std::string& ori_what) {
  ImuSequence imu;
  imu.fps = fps;
  imu.acceleration.resize(frames);
  imu.orientation.resize(frames);
  for (std::size_t t = 0; t < frames; ++t)
    for (int l = 0; l < kLocationCount; ++l) {
      const std::size_t ai = t * acc_layout.stride + acc_layout.offset + 3 * static_cast<std::size_t>(site[l]);
      const std::size_t oi = t * ori_layout.stride + ori_layout.offset + 9 * static_cast<std::size_t>(site[l]);
      if (ai + 3 > acc.size() || oi + 9 > ori.size())
        throw std::invalid_argument("imus_from_arrays: the layout reaches outside the arrays");
      const double* a = acc.data() + ai;
      const double* o = ori.data() + oi;
      imu.acceleration[t][l] = Eigen::Vector3d(a[0], a[1], a[2]);
      if (!(imu.acceleration[t][l].cwiseAbs().maxCoeff() <= kMaxRecordedAcceleration))
        throw InputError(acc_what + ": frame " + std::to_string(t) + ", " + kLocationNames[l] +
                         ": acceleration beyond ±2000 m/s² (or not a number)");
      Eigen::Matrix3d& R = imu.orientation[t][l];
      R << o[0], o[1], o[2], o[3], o[4], o[5], o[6], o[7], o[8];
      if (!is_rotation(R, 0.05))
        throw InputError(ori_what + ": frame " + std::to_string(t) + ", " + kLocationNames[l] +
                         ": not a rotation matrix");
    }
  return imu;
}

ImuSequence read_imu_file(const std::string& path) {
  const NpzArchive a = read_npz(path);
  const NpyArray& acc = npz_get(a, "acc", path);
  const NpyArray& ori = npz_get(a, "ori", path);
  if (acc.shape.size() != 3 || acc.shape[1] != kLocationCount || acc.shape[2] != 3)
    throw InputError(path + ":acc: expected shape (N, 5, 3)");
  const std::int64_t n = acc.shape[0];
  const bool ori_ok =
      (ori.shape.size() == 3 && ori.shape[0] == n && ori.shape[1] == kLocationCount && ori.shape[2] == 9) ||
      (ori.shape.size() == 4 && ori.shape[0] == n && ori.shape[1] == kLocationCount && ori.shape[2] == 3 &&
       ori.shape[3] == 3);
  if (!ori_ok) throw InputError(path + ":ori: expected shape (N, 5, 9) or (N, 5, 3, 3) with N = " + std::to_string(n));
  ImuSequence imu;
  imu.fps = 25.0;
  if (a.count("fps")) {
    const NpyArray& fa = npz_get(a, "fps", path);  // refuses element types the project does not read
    if (fa.dtype != DType::f32 && fa.dtype != DType::f64 && fa.dtype != DType::i32 && fa.dtype != DType::i64 &&
        fa.dtype != DType::u32)
      throw InputError(path + ":fps: expected a number (Hz)");
    const std::vector<double> f = fa.to_doubles();
    if (f.size() != 1) throw InputError(path + ":fps: expected a scalar");
    check_frame_rate(f[0], path + ":fps");
    imu.fps = f[0];
  }
  const std::vector<double> av = acc.to_doubles(), ov = ori.to_doubles();
  for (const double x : av)
    if (!std::isfinite(x)) throw InputError(path + ":acc: holds NaN or infinite values");
  for (const double x : ov)
    if (!std::isfinite(x)) throw InputError(path + ":ori: holds NaN or infinite values");
  const double fps = imu.fps;
  imu = imus_from_arrays(av, {kLocationCount * 3, 0}, ov, {kLocationCount * 9, 0}, kSitesInOrder,
                         static_cast<std::size_t>(n), fps, path + ":acc", path + ":ori");
  return imu;
}

void write_imu_file(const ImuSequence& imu, const std::string& path) {
  const std::int64_t n = imu.frame_count();
  std::vector<double> acc, ori;
  acc.reserve(n * kLocationCount * 3);
  ori.reserve(n * kLocationCount * 9);
  for (std::int64_t f = 0; f < n; ++f)
    for (int l = 0; l < kLocationCount; ++l) {
      for (int c = 0; c < 3; ++c) acc.push_back(imu.acceleration[f][l][c]);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) ori.push_back(imu.orientation[f][l](r, c));
    }
  NpzArchive a;
  a["acc"] = NpyArray::from_doubles(acc, {n, kLocationCount, 3});
  a["ori"] = NpyArray::from_doubles(ori, {n, kLocationCount, 9});
  a["fps"] = NpyArray::from_doubles(std::span<const double>(&imu.fps, 1), {});
  write_npz(path, a);
}

ImuSequence resample_imus(const ImuSequence& imu, double fps) {
  if (!(fps > 0)) throw InputError("IMU resampling: the rate must be positive");
  const long n = imu.frame_count();
  if (n < 2) throw InputError("IMU resampling: fewer than 2 frames");
  ImuSequence out;
  out.fps = fps;
  const long m = resampled_count(n, imu.fps, fps);
  out.acceleration.resize(m);
  out.orientation.resize(m);
  const bool positions = imu.position.size() == static_cast<std::size_t>(n);
  if (positions) out.position.resize(m);
  for (long i = 0; i < m; ++i) {
    const auto [k, u] = source_position(i, imu.fps, fps, n);
    const long k1 = std::min(k + 1, n - 1);
    for (int l = 0; l < kLocationCount; ++l) {
      out.acceleration[i][l] = (1 - u) * imu.acceleration[k][l] + u * imu.acceleration[k1][l];
      const Eigen::Quaterniond a(imu.orientation[k][l]), b(imu.orientation[k1][l]);
      out.orientation[i][l] = a.normalized().slerp(u, b.normalized()).toRotationMatrix();
      if (positions) out.position[i][l] = (1 - u) * imu.position[k][l] + u * imu.position[k1][l];
    }
  }
  return out;
}

}  // namespace imuposer
