#include "imuposer/imu/training_data.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <set>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_lock.h"
#include "imuposer/core/npz.h"
#include "imuposer/core/option_error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/imu/imu_synthesis.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
constexpr double kFps = 25.0;

int mirror_joint(int j) {
  static constexpr int kPair[kSmplJointCount] = {0,  2,  1,  3,  5,  4,  6,  8,  7,  9,  11, 10,
                                                 12, 14, 13, 15, 17, 16, 19, 18, 21, 20, 23, 22};
  return kPair[j];
}

// Sequences accumulated for one split until a shard is full.
struct ShardWriter {
  ShardWriter(std::string d, std::string s, long l) : dir(std::move(d)), split(std::move(s)), limit(l) {}
  std::string dir, split;
  long limit;
  int index = 0;
  std::vector<float> acc, ori, pose, trans;
  std::vector<std::int64_t> starts{0};
  nlohmann::ordered_json sequences = nlohmann::ordered_json::array();
  std::vector<std::string> written;

  // Appends one sequence; returns its frame count (IMUs and targets share resample_grid.h's grid).
  long add(const ImuSequence& imu, const Motion& targets, const nlohmann::ordered_json& info) {
    const long n = std::min<long>(imu.frame_count(), targets.frame_count());
    for (long f = 0; f < n; ++f) {
      for (int l = 0; l < kLocationCount; ++l) {
        for (int c = 0; c < 3; ++c) acc.push_back(static_cast<float>(imu.acceleration[f][l][c]));
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) ori.push_back(static_cast<float>(imu.orientation[f][l](r, c)));
      }
      for (int j = 0; j < kSmplJointCount; ++j) {
        const Eigen::Vector3d aa = matrix_to_axis_angle(targets.frames[f].rotations[j]);
        for (int c = 0; c < 3; ++c) pose.push_back(static_cast<float>(aa[c]));
      }
      for (int c = 0; c < 3; ++c) trans.push_back(static_cast<float>(targets.frames[f].translation[c]));
    }
    starts.push_back(starts.back() + n);
    nlohmann::ordered_json s = info;
    s["frames"] = n;
    sequences.push_back(s);
    if (starts.back() >= limit) flush();
    return n;
  }

  void flush() {
    if (starts.size() < 2) return;
    const std::int64_t n = starts.back();
    char name[64];
    std::snprintf(name, sizeof name, "%s_%04d.npz", split.c_str(), index++);
    NpzArchive a;
    a["acc"] = NpyArray::from_floats(acc, {n, kLocationCount, 3});
    a["ori"] = NpyArray::from_floats(ori, {n, kLocationCount, 9});
    a["pose"] = NpyArray::from_floats(pose, {n, 72});
    a["trans"] = NpyArray::from_floats(trans, {n, 3});
    a["starts"] = NpyArray::from_int64(starts, {static_cast<std::int64_t>(starts.size())});
    const std::string meta = nlohmann::ordered_json{{"fps", kFps}, {"sequences", sequences}}.dump();
    a["meta"] = NpyArray::from_bytes(
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(meta.data()), meta.size()),
        {static_cast<std::int64_t>(meta.size())});
    write_npz((fs::path(dir) / name).string(), a);
    written.push_back(name);
    acc.clear();
    ori.clear();
    pose.clear();
    trans.clear();
    starts.assign(1, 0);
    sequences = nlohmann::ordered_json::array();
  }
};

}  // namespace

Motion mirror_motion(const Motion& m) {
  Motion out = m;
  const Eigen::Matrix3d M = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  for (std::size_t f = 0; f < m.frames.size(); ++f) {
    for (int j = 0; j < kSmplJointCount; ++j)
      out.frames[f].rotations[j] = M * m.frames[f].rotations[mirror_joint(j)] * M;
    out.frames[f].translation.x() = -m.frames[f].translation.x();
  }
  return out;
}

SynthSummary synthesize_dataset(const BodyModel& body, const SynthOptions& o,
                                const std::function<void(int, int, long)>& progress) {
  std::error_code ec;
  if (!fs::is_directory(o.motions_dir, ec)) throw InputError(o.motions_dir + ": no such folder");
  if (!o.imu_dir.empty() && !fs::is_directory(o.imu_dir, ec)) throw InputError(o.imu_dir + ": no such folder");
  const bool recorded = !o.imu_dir.empty(), mirror = o.mirror && !recorded;
  if (fs::exists(o.out_dir, ec) && !fs::is_directory(o.out_dir, ec))
    throw InputError(o.out_dir + ": exists and is not a folder");
  if (!(o.val_fraction >= 0 && o.val_fraction < 1)) throw OptionError("val_fraction", "\x1f must be in [0, 1)");
  if (o.shard_frames < 1) throw OptionError("shard_frames", "\x1f must be positive");
  if (!(o.heading_error_deg >= 0 && o.heading_error_deg <= 180))
    throw OptionError("heading_error_deg", "\x1f must be in [0, 180]");
  std::vector<fs::path> clips;
  for (const std::string& f : list_motions(o.motions_dir)) clips.emplace_back(f);
  auto subject_of = [&](const fs::path& p) {
    const fs::path rel = fs::relative(p.parent_path(), o.motions_dir);
    return rel.empty() || rel == "." ? std::string("(top)") : rel.string();
  };
  std::set<std::string> subject_set;
  for (const auto& c : clips) subject_set.insert(subject_of(c));
  std::vector<std::string> subjects(subject_set.begin(), subject_set.end());
  std::mt19937_64 rng(o.seed);
  std::vector<std::string> shuffled = subjects;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  std::size_t n_val = o.val_fraction > 0
                          ? std::max<std::size_t>(1, std::lround(o.val_fraction * static_cast<double>(subjects.size())))
                          : 0;
  if (subjects.size() < 2) n_val = 0;
  n_val = std::min(n_val, subjects.size() - 1);
  std::set<std::string> val(shuffled.begin(), shuffled.begin() + static_cast<long>(n_val));
  if (!o.val_subjects.empty()) {
    val.clear();
    for (const auto& v : o.val_subjects) {
      if (!subject_set.count(v))
        throw OptionError("val_subjects", "\x1f: no subject '" + v + "' below " + o.motions_dir);
      val.insert(v);
    }
  }

  fs::create_directories(o.out_dir, ec);
  if (ec) throw InputError(o.out_dir + ": cannot create the folder");
  const fs::path out(o.out_dir), staging = out / ".synth-staging";
  std::optional<FileLock> lock = FileLock::try_acquire((out / ".synth.lock").string());
  if (!lock) throw InputError(o.out_dir + ": another `imuposer synth` is writing this folder (wait for it to finish)");
  fs::remove_all(staging, ec);  // a killed run's partial shards
  fs::create_directory(staging, ec);
  if (ec) throw InputError(staging.string() + ": cannot create the folder (" + ec.message() + ")");
  struct RemoveOnFailure {  // a failed run's shards (the previous dataset stays as it was)
    fs::path dir;
    ~RemoveOnFailure() {
      std::error_code e;
      if (!dir.empty()) fs::remove_all(dir, e);
    }
  } remove_on_failure{staging};
  SynthSummary summary;
  for (const auto& s : subjects) (val.count(s) ? summary.val_subjects : summary.train_subjects).push_back(s);
  ShardWriter train(staging.string(), "train", o.shard_frames), valw(staging.string(), "val", o.shard_frames);
  std::uniform_real_distribution<double> random_turn(0.0, 2 * M_PI),
      calibration_error(-o.heading_error_deg * M_PI / 180, o.heading_error_deg * M_PI / 180);
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const std::string path = clips[i].string();
    Motion m = read_amass_motion(path);
    if (m.frame_count() < 3) {  // a second difference needs three frames: skipped, listed in the manifest
      summary.skipped.push_back(fs::relative(clips[i], o.motions_dir).string());
      if (progress) progress(static_cast<int>(i + 1), static_cast<int>(clips.size()), summary.frames);
      continue;
    }
    const std::string subject = subject_of(clips[i]);
    ShardWriter& w = val.count(subject) ? valw : train;
    for (int mirrored = 0; mirrored <= (mirror ? 1 : 0); ++mirrored) {
      Motion seq = mirrored ? mirror_motion(m) : m;
      double yaw = 0.0;  // the turn applied (radians)
      if (o.heading == HeadingMode::random) yaw = random_turn(rng);
      if (o.heading == HeadingMode::calibrated) yaw = -facing_angle(seq, 0) + calibration_error(rng);
      if (yaw != 0.0) seq = rotate_heading(seq, yaw);
      const Motion targets = resample(seq, kFps);
      ImuSequence imu;
      if (recorded) {
        imu = read_recorded_imus(o.imu_dir, o.motions_dir, path, kFps, targets.frame_count());
        turn_imus(imu, yaw);
      } else {
        imu = synthesize_imus(body, seq, kFps);
      }
      summary.frames += w.add(imu, targets,
                              {{"source", fs::relative(clips[i], o.motions_dir).string()},
                               {"subject", subject},
                               {"mirrored", mirrored == 1},
                               {"heading_deg", yaw * 180 / M_PI}});
      ++summary.sequences;
    }
    ++summary.clips;
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(clips.size()), summary.frames);
  }
  train.flush();
  valw.flush();
  summary.shards = static_cast<int>(train.written.size() + valw.written.size());
  nlohmann::ordered_json manifest = {
      {"fps", kFps},
      {"train", {{"subjects", summary.train_subjects}, {"shards", train.written}}},
      {"val", {{"subjects", summary.val_subjects}, {"shards", valw.written}}},
      {"clips", summary.clips},
      {"skipped_short_clips", summary.skipped},
      {"sequences", summary.sequences},
      {"frames", summary.frames},
      {"seed", o.seed},
      {"mirror", mirror},
      {"imus", recorded ? "recorded" : "virtual"},
      {"heading", heading_mode_name(o.heading)},
      {"heading_error_deg", o.heading == HeadingMode::calibrated ? o.heading_error_deg : 0.0}};
  // Commit: the previous manifest's shards, the finished shards moved into place, the new manifest,
  // then the previous shards the new manifest does not list.
  const fs::path mpath = out / "manifest.json";
  std::set<std::string> previous;
  try {
    const nlohmann::json old = nlohmann::json::parse(read_text_file(mpath.string(), "synth manifest"));
    for (const char* split : {"train", "val"})
      for (const auto& n : old.at(split).at("shards")) previous.insert(n.get<std::string>());
  } catch (const std::exception&) {  // none, or unreadable: nothing of it to remove
  }
  for (const std::vector<std::string>* names : {&train.written, &valw.written})
    for (const std::string& n : *names) {
      fs::rename(staging / n, out / n, ec);
      if (ec) throw InputError((out / n).string() + ": cannot move into place (" + ec.message() + ")");
      previous.erase(n);
    }
  write_text_file(mpath.string(), manifest.dump(2) + "\n");
  for (const std::string& n : previous)
    if (fs::path(n).filename() == fs::path(n)) fs::remove(out / n, ec);  // a plain name in OUT only
  return summary;  // remove_on_failure removes the (now empty) staging folder
}

}  // namespace imuposer
