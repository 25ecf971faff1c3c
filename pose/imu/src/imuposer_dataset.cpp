#include "imuposer/imu/imuposer_dataset.h"

#include <cmath>

#include "imuposer/core/error.h"
#include "imuposer/core/pickle.h"
#include "imuposer/imu/imu_file.h"

namespace imuposer {

std::optional<RecordedSequence> read_imuposer_sequence(const std::string& path, double fps, std::string& skipped) {
  check_frame_rate(fps, "--fps");
  const Pickle p = read_pickle_file(path);
  if (p.root().kind != PickleValue::Kind::dict)
    throw InputError(path + ": not a dict (an IMUPoser dataset file holds imu, pose, trans, betas)");
  const auto get = [&](const std::string& key, std::int64_t width, bool required) -> std::optional<NpyArray> {
    const PickleValue* v = p.find(p.root(), key);
    if (!v) {
      if (required)
        throw InputError(path + ":" + key + ": missing (an IMUPoser dataset file holds imu, pose, trans, betas)");
      return std::nullopt;
    }
    NpyArray a = p.to_array(*v, key);
    if (a.shape.size() != 2 || a.shape[1] != width)
      throw InputError(path + ":" + key + ": expected shape (N, " + std::to_string(width) + ")");
    return a;
  };
  const NpyArray imu = *get("imu", 60, true), pose = *get("pose", 72, true);
  const std::optional<NpyArray> trans = get("trans", 3, false);
  const std::int64_t n = imu.shape[0];
  if (pose.shape[0] != n || (trans && trans->shape[0] != n))
    throw InputError(path + ": imu, pose and trans have different frame counts");
  const std::vector<double> iv = imu.to_doubles(), pv = pose.to_doubles();
  const std::vector<double> tv =
      trans ? trans->to_doubles() : std::vector<double>(static_cast<std::size_t>(3 * n), 0.0);
  for (const auto* v : {&iv, &pv, &tv})
    for (const double x : *v) {
      if (std::isinf(x)) throw InputError(path + ": holds infinite values");
      if (std::isnan(x)) {
        skipped = "NaN in the data";
        return std::nullopt;
      }
    }
  if (n < 3) {
    skipped = std::to_string(n) + " frames (fewer than 3)";
    return std::nullopt;
  }
  RecordedSequence r;
  NpzArchive m;
  m["poses"] = pose;
  m["trans"] = NpyArray::from_doubles(tv, {n, 3});
  m["mocap_framerate"] = NpyArray::from_doubles(std::span<const double>(&fps, 1), {});
  if (const PickleValue* b = p.find(p.root(), "betas")) m["betas"] = p.to_array(*b, "betas");
  r.motion = amass_motion_from_archive(m, path);
  r.imu = imus_from_arrays(iv, {60, 0}, iv, {60, 15}, kSitesInOrder, static_cast<std::size_t>(n), fps, path + ":imu",
                           path + ":imu");
  return r;
}

}  // namespace imuposer
