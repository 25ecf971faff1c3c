#include "imuposer/imu/processed_dataset.h"

#include <cmath>
#include <filesystem>

#include "imuposer/core/error.h"
#include "imuposer/core/pickle.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/motion/plausible_values.h"
#include "imuposer/motion/prediction_file.h"

namespace imuposer {
namespace {
namespace fs = std::filesystem;

// The list `v` holds (one tensor per sequence) as arrays; `what` names it ("pose.pt", "dip_train.pt:acc").
std::vector<NpyArray> arrays_of_list(const Pickle& p, const PickleValue& v, const std::string& what) {
  if (v.kind != PickleValue::Kind::list && v.kind != PickleValue::Kind::tuple)
    throw InputError(what + ": expected a list of tensors (one per sequence)");
  std::vector<NpyArray> out;
  out.reserve(v.items.size());
  for (std::size_t i = 0; i < v.items.size(); ++i) out.push_back(p.to_array(p.at(v.items[i]), std::to_string(i)));
  return out;
}

std::vector<NpyArray> list_file(const fs::path& file) {
  const Pickle p = read_pickle_file(file.string());
  return arrays_of_list(p, p.root(), file.string());
}

bool has_nan(const std::vector<double>& v) {
  for (const double x : v)
    if (std::isnan(x)) return true;
  return false;
}

// One sequence from its arrays (acc/ori may hold 5 or 6 sites; the first five are lw rw lp rp h).
ProcessedSequence make_sequence(const NpyArray& pose, const NpyArray* tran, const NpyArray* shape, const NpyArray& acc,
                                const NpyArray& ori, double fps, const std::string& what) {
  ProcessedSequence out;
  const std::int64_t n = pose.shape.empty() ? 0 : pose.shape[0];
  const auto sites = [&](const NpyArray& a, std::initializer_list<std::int64_t> tail, const char* key) {
    bool ok = a.shape.size() == tail.size() + 2 && a.shape[0] == n && (a.shape[1] == 5 || a.shape[1] == 6);
    std::size_t k = 2;
    for (const std::int64_t d : tail) ok = ok && a.shape[k++] == d;
    if (!ok)
      throw InputError(what + ": " + key + " of shape (" + std::to_string(n) + ", 6" +
                       (tail.size() == 1 ? ", 3" : ", 3, 3") + ") expected (the pose's frames, 6 sites)");
    return a.shape[1];
  };
  const std::int64_t acc_sites = sites(acc, {3}, "acc"), ori_sites = sites(ori, {3, 3}, "ori");
  if (tran && (tran->shape.size() != 2 || tran->shape[0] != n || tran->shape[1] != 3))
    throw InputError(what + ": tran of shape (" + std::to_string(n) + ", 3) expected");
  const std::vector<double> av = acc.to_doubles(), ov = ori.to_doubles();
  const std::vector<double> tv = tran ? tran->to_doubles() : std::vector<double>(static_cast<std::size_t>(3 * n), 0.0);
  const std::vector<double> pv = pose.to_doubles();
  for (const auto* v : {&av, &ov, &tv, &pv})
    for (const double x : *v)
      if (std::isinf(x)) throw InputError(what + ": holds infinite values");
  if (has_nan(av) || has_nan(ov) || has_nan(tv) || has_nan(pv)) {
    out.skipped = "NaN in the data";
    return out;
  }
  if (n < 3) {
    out.skipped = std::to_string(n) + " frames (fewer than 3)";
    return out;
  }
  RecordedSequence r;
  r.motion = motion_from_pose_array(pose, fps, what + ": pose");
  for (std::int64_t t = 0; t < n; ++t) {
    r.motion.frames[static_cast<std::size_t>(t)].translation = Eigen::Vector3d(tv[3 * t], tv[3 * t + 1], tv[3 * t + 2]);
    check_translation(r.motion.frames[static_cast<std::size_t>(t)].translation, what + ": tran", t);
  }
  if (shape) {
    const std::vector<double> b = shape->to_doubles();
    if (shape->shape.size() != 1 || b.empty())
      throw InputError(what + ": shape (betas) of 1 to " + std::to_string(kMaxBetas) +
                       " numbers expected (one vector per sequence)");
    r.motion.betas = checked_betas(b, what + ": shape (betas)");
  }
  r.imu = imus_from_arrays(av, {static_cast<std::size_t>(acc_sites) * 3, 0}, ov,
                           {static_cast<std::size_t>(ori_sites) * 9, 0}, kSitesInOrder, static_cast<std::size_t>(n),
                           fps, what + ": acc", what + ": ori");
  out.data = std::move(r);
  return out;
}

void check_count(std::size_t got, std::size_t want, const std::string& what) {
  if (got != want)
    throw InputError(what + ": " + std::to_string(got) + " sequences, but pose has " + std::to_string(want));
}

}  // namespace

bool is_processed_set_folder(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / "pose.pt", ec);
}

ProcessedSet read_processed_set(const std::string& path, double fps) {
  std::error_code ec;
  ProcessedSet set;
  if (fs::is_directory(path, ec)) {
    const fs::path dir(path);
    set.fps = fps > 0 ? fps : kProcessedFolderFps;
    check_frame_rate(set.fps, "--fps");
    const std::vector<NpyArray> pose = list_file(dir / "pose.pt");
    // A name that exists in the folder in any form (a dangling or looping link, an unreadable file) is
    // read, and fails naming itself; only a missing one is absent.
    const auto present = [&](const char* name) { return fs::exists(fs::symlink_status(dir / name, ec)); };
    const auto optional_list = [&](const char* name) -> std::optional<std::vector<NpyArray>> {
      if (!present(name)) return std::nullopt;
      std::vector<NpyArray> v = list_file(dir / name);
      check_count(v.size(), pose.size(), (dir / name).string());
      return v;
    };
    const auto tran = optional_list("tran.pt"), shape = optional_list("shape.pt");
    const char* acc_name = "accs.pt";
    const char* ori_name = "oris.pt";
    set.imus = "accs.pt, oris.pt (recorded)";
    if (!present(acc_name) && !present(ori_name)) {
      acc_name = "vacc.pt";
      ori_name = "vrot.pt";
      set.imus = "vacc.pt, vrot.pt (the official virtual IMUs)";
    }
    for (const char* f : {acc_name, ori_name})
      if (!present(f))
        throw InputError((dir / f).string() +
                         ": missing (a processed set holds accs.pt + oris.pt or vacc.pt + vrot.pt)");
    const auto acc = optional_list(acc_name), ori = optional_list(ori_name);
    for (std::size_t i = 0; i < pose.size(); ++i)
      set.sequences.push_back(make_sequence(pose[i], tran ? &(*tran)[i] : nullptr, shape ? &(*shape)[i] : nullptr,
                                            (*acc)[i], (*ori)[i], set.fps, path + ": sequence " + std::to_string(i)));
    return set;
  }
  set.fps = fps > 0 ? fps : kProcessedDictFps;
  check_frame_rate(set.fps, "--fps");
  const Pickle p = read_pickle_file(path);
  if (p.root().kind != PickleValue::Kind::dict)
    throw InputError(path + ": not a dict (a 25 fps processed file holds pose, tran, shape, acc, ori)");
  const auto list = [&](const char* key, bool required) -> std::optional<std::vector<NpyArray>> {
    const PickleValue* v = p.find(p.root(), key);
    if (!v) {
      if (required) throw InputError(path + ":" + key + ": missing (a 25 fps processed file holds pose, acc, ori)");
      return std::nullopt;
    }
    return arrays_of_list(p, *v, path + ":" + key);
  };
  const auto pose = list("pose", true), acc = list("acc", true), ori = list("ori", true);
  const auto tran = list("tran", false), shape = list("shape", false);
  for (const auto& [name, l] : {std::pair{"acc", &acc}, {"ori", &ori}, {"tran", &tran}, {"shape", &shape}})
    if (*l) check_count((*l)->size(), pose->size(), path + ":" + name);
  set.imus = "acc, ori";
  for (std::size_t i = 0; i < pose->size(); ++i)
    set.sequences.push_back(make_sequence((*pose)[i], tran ? &(*tran)[i] : nullptr, shape ? &(*shape)[i] : nullptr,
                                          (*acc)[i], (*ori)[i], set.fps, path + ": sequence " + std::to_string(i)));
  return set;
}

}  // namespace imuposer
