#include "imuposer/imu/dip_imu.h"

#include <cmath>

#include "imuposer/core/error.h"
#include "imuposer/core/pickle.h"
#include "imuposer/imu/imu_file.h"

namespace imuposer {

void fill_nan_from_neighbours(std::vector<double>& x, std::size_t frames, std::size_t width, int passes) {
  for (int p = 0; p < passes; ++p) {
    for (const int dir : {+1, -1}) {  // from the previous frame, then from the next
      const std::vector<double> before = x;
      for (std::size_t t = 0; t < frames; ++t) {
        if ((dir > 0 && t == 0) || (dir < 0 && t + 1 == frames)) continue;
        const std::size_t s = dir > 0 ? t - 1 : t + 1;
        for (std::size_t k = 0; k < width; ++k)
          if (std::isnan(x[t * width + k])) x[t * width + k] = before[s * width + k];
      }
    }
  }
}

namespace {

std::string shape_text(const std::vector<std::int64_t>& shape) {
  std::string t = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) t += (i ? ", " : "") + std::to_string(shape[i]);
  return t + (shape.size() == 1 ? ",)" : ")");
}

// The array under `key` with `shape` (−1 first: N frames, the same for every key; `frames_of` names
// the key N came from); throws naming the key, its shape and what was expected.
std::vector<double> get(const Pickle& p, const std::string& key, const std::vector<std::int64_t>& shape,
                        std::int64_t& frames, std::string& frames_of) {
  if (p.root().kind != PickleValue::Kind::dict)
    throw InputError(p.what() + ": not a dict of arrays (a DIP-IMU file holds imu_acc, imu_ori and gt)");
  const PickleValue* v = p.find(p.root(), key);
  if (!v) throw InputError(p.what() + ":" + key + ": missing (a DIP-IMU file holds imu_acc, imu_ori and gt)");
  const NpyArray a = p.to_array(*v, key);
  bool ok = a.shape.size() == shape.size();
  for (std::size_t i = 1; ok && i < shape.size(); ++i) ok = a.shape[i] == shape[i];
  std::string want = "(N";
  for (std::size_t i = 1; i < shape.size(); ++i) want += ", " + std::to_string(shape[i]);
  want += ")";
  if (!ok) throw InputError(p.what() + ":" + key + ": shape " + shape_text(a.shape) + " (expected " + want + ")");
  if (frames >= 0 && a.shape[0] != frames)
    throw InputError(p.what() + ":" + key + ": " + std::to_string(a.shape[0]) + " frames, " + frames_of + " " +
                     std::to_string(frames));
  frames = a.shape[0];
  frames_of = key;
  std::vector<double> d = a.to_doubles();
  for (const double x : d)
    if (std::isinf(x)) throw InputError(p.what() + ":" + key + ": holds infinite values");
  return d;
}

bool has_nan(const std::vector<double>& v) {
  for (const double x : v)
    if (std::isnan(x)) return true;
  return false;
}

}  // namespace

std::optional<RecordedSequence> read_dip_imu_sequence(const std::string& path, std::string& skipped) {
  const Pickle p = read_pickle_file(path);
  std::int64_t n = -1;
  std::string n_of;
  const std::vector<double> acc17 = get(p, "imu_acc", {-1, kDipSensorCount, 3}, n, n_of);
  const std::vector<double> ori17 = get(p, "imu_ori", {-1, kDipSensorCount, 3, 3}, n, n_of);
  std::vector<double> gt = get(p, "gt", {-1, 72}, n, n_of);
  const std::size_t N = static_cast<std::size_t>(n);
  std::vector<double> acc(N * kLocationCount * 3), ori(N * kLocationCount * 9);
  for (std::size_t t = 0; t < N; ++t)
    for (int l = 0; l < kLocationCount; ++l) {
      const std::size_t s = static_cast<std::size_t>(kDipSensorOfLocation[l]);
      for (int c = 0; c < 3; ++c) acc[(t * kLocationCount + l) * 3 + c] = acc17[(t * kDipSensorCount + s) * 3 + c];
      for (int c = 0; c < 9; ++c) ori[(t * kLocationCount + l) * 9 + c] = ori17[(t * kDipSensorCount + s) * 9 + c];
    }
  fill_nan_from_neighbours(acc, N, kLocationCount * 3, kDipFillPasses);
  fill_nan_from_neighbours(ori, N, kLocationCount * 9, kDipFillPasses);
  if (n <= 2 * kDipTrimFrames + 2) {
    skipped = std::to_string(n) + " frames (fewer than " + std::to_string(2 * kDipTrimFrames + 3) + ")";
    return std::nullopt;
  }
  const std::size_t first = kDipTrimFrames, count = N - 2 * kDipTrimFrames;
  const auto trim = [&](const std::vector<double>& v, std::size_t width) {
    return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(first * width),
                               v.begin() + static_cast<std::ptrdiff_t>((first + count) * width));
  };
  acc = trim(acc, kLocationCount * 3);
  ori = trim(ori, kLocationCount * 9);
  gt = trim(gt, 72);
  if (has_nan(acc) || has_nan(ori) || has_nan(gt)) {
    skipped = std::string("NaN left after filling (in ") +
              (has_nan(acc)   ? "imu_acc"
               : has_nan(ori) ? "imu_ori"
                              : "gt") +
              ")";
    return std::nullopt;
  }
  RecordedSequence r;
  NpzArchive m;
  m["poses"] = NpyArray::from_doubles(gt, {static_cast<std::int64_t>(count), 72});
  m["mocap_framerate"] = NpyArray::from_doubles(std::span<const double>(&kDipFps, 1), {});
  r.motion = amass_motion_from_archive(m, path);
  r.imu = imus_from_arrays(acc, {kLocationCount * 3, 0}, ori, {kLocationCount * 9, 0}, kSitesInOrder, count, kDipFps,
                           path + ":imu_acc", path + ":imu_ori");
  return r;
}

}  // namespace imuposer
