#include "imuposer/imu/training_data.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <regex>
#include <set>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/body/body_digest.h"
#include "imuposer/core/digest.h"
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

// One sequence as its shard stores it (float32; IMUs and targets share resample_grid.h's grid).
struct SequenceFloats {
  std::vector<float> acc, ori, pose, trans;
  long frames = 0;
  nlohmann::ordered_json info;  // source, subject, mirrored, heading_deg
};

SequenceFloats sequence_floats(const ImuSequence& imu, const Motion& targets, nlohmann::ordered_json info) {
  SequenceFloats q;
  q.frames = std::min<long>(imu.frame_count(), targets.frame_count());
  for (long f = 0; f < q.frames; ++f) {
    for (int l = 0; l < kLocationCount; ++l) {
      for (int c = 0; c < 3; ++c) q.acc.push_back(static_cast<float>(imu.acceleration[f][l][c]));
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) q.ori.push_back(static_cast<float>(imu.orientation[f][l](r, c)));
    }
    for (int j = 0; j < kSmplJointCount; ++j) {
      const Eigen::Vector3d aa = matrix_to_axis_angle(targets.frames[f].rotations[j]);
      for (int c = 0; c < 3; ++c) q.pose.push_back(static_cast<float>(aa[c]));
    }
    for (int c = 0; c < 3; ++c) q.trans.push_back(static_cast<float>(targets.frames[f].translation[c]));
  }
  q.info = std::move(info);
  return q;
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

  // Appends one sequence (its floats as sequence_floats makes them); returns its frame count.
  long add(const SequenceFloats& q) {
    acc.insert(acc.end(), q.acc.begin(), q.acc.end());
    ori.insert(ori.end(), q.ori.begin(), q.ori.end());
    pose.insert(pose.end(), q.pose.begin(), q.pose.end());
    trans.insert(trans.end(), q.trans.begin(), q.trans.end());
    starts.push_back(starts.back() + q.frames);
    nlohmann::ordered_json s = q.info;
    s["frames"] = q.frames;
    sequences.push_back(s);
    if (starts.back() >= limit) flush();
    return q.frames;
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

namespace {

// What every shard of a run agrees on before any clip is made: the clips, the split, and the digest of the
// inputs (motions and recorded IMUs by path, size and modification time; the body; every option).
struct SynthPlan {
  std::vector<fs::path> clips;
  std::vector<std::string> subjects;
  std::set<std::string> val;
  bool recorded = false, mirror = false;
  std::string digest;
  std::string subject_of(const fs::path& p, const std::string& motions_dir) const {
    const fs::path rel = fs::relative(p.parent_path(), motions_dir);
    return rel.empty() || rel == "." ? std::string("(top)") : rel.string();
  }
};


SynthPlan plan_synthesis(const BodyModel& body, const SynthOptions& o) {
  std::error_code ec;
  if (!fs::is_directory(o.motions_dir, ec)) throw InputError(o.motions_dir + ": no such folder");
  if (!o.imu_dir.empty() && !fs::is_directory(o.imu_dir, ec)) throw InputError(o.imu_dir + ": no such folder");
  if (fs::exists(o.out_dir, ec) && !fs::is_directory(o.out_dir, ec))
    throw InputError(o.out_dir + ": exists and is not a folder");
  if (!(o.val_fraction >= 0 && o.val_fraction < 1)) throw OptionError("val_fraction", "\x1f must be in [0, 1)");
  if (o.shard_frames < 1) throw OptionError("shard_frames", "\x1f must be positive");
  if (!(o.heading_error_deg >= 0 && o.heading_error_deg <= 180))
    throw OptionError("heading_error_deg", "\x1f must be in [0, 180]");
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards) throw OptionError("shard", "\x1f: K must be 1 … N");
  if (o.bodies == BodyFamily::shapes && body.shape_count() == 0)
    throw InputError("--bodies shapes: the body '" + body.name +
                     "' has no shape blend shapes (betas); give an SMPL or MakeHuman body, or use --bodies proportions");
  SynthPlan p;
  p.recorded = !o.imu_dir.empty();
  p.mirror = o.mirror && !p.recorded;
  for (const std::string& f : list_motions(o.motions_dir)) p.clips.emplace_back(f);
  std::set<std::string> subject_set;
  for (const auto& c : p.clips) subject_set.insert(p.subject_of(c, o.motions_dir));
  p.subjects.assign(subject_set.begin(), subject_set.end());
  std::mt19937_64 rng(o.seed);
  std::vector<std::string> shuffled = p.subjects;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  std::size_t n_val = o.val_fraction > 0
                          ? std::max<std::size_t>(1, std::lround(o.val_fraction * static_cast<double>(p.subjects.size())))
                          : 0;
  if (p.subjects.size() < 2) n_val = 0;
  n_val = std::min(n_val, p.subjects.size() - 1);
  p.val = std::set<std::string>(shuffled.begin(), shuffled.begin() + static_cast<long>(n_val));
  if (!o.val_subjects.empty()) {
    p.val.clear();
    for (const auto& v : o.val_subjects) {
      if (!subject_set.count(v))
        throw OptionError("val_subjects", "\x1f: no subject '" + v + "' below " + o.motions_dir);
      p.val.insert(v);
    }
  }
  Digest d;
  d.text("synth/1");
  d.text(body_digest(body));
  for (const fs::path& c : p.clips) {
    digest_file_facts(d, c.string(), o.motions_dir);
    if (p.recorded)
      digest_file_facts(d, (fs::path(o.imu_dir) / c.lexically_relative(o.motions_dir)).string(), o.imu_dir);
  }
  for (const std::string& v : p.val) d.text(v);
  d.text(std::string(p.recorded ? "recorded" : "virtual") + (p.mirror ? "/mirror" : "") + "/" +
         heading_mode_name(o.heading));
  d.number(o.heading_error_deg);
  if (o.bodies != BodyFamily::fixed) d.text(std::string("bodies/") + body_family_name(o.bodies));
  d.bytes(&o.seed, sizeof o.seed);
  d.bytes(&o.shard_frames, sizeof o.shard_frames);
  p.digest = d.hex();
  return p;
}

// Synthesizes `seq` (already turned) on a body drawn from o.bodies for clip i's sequence `mirrored`, the
// root's travel about its first frame scaled by the drawn body's leg length; returns what was drawn.
nlohmann::ordered_json synthesize_on_drawn_body(const BodyModel& body, const SynthOptions& o, std::size_t i,
                                                int mirrored, Motion seq, ImuSequence& imu) {
  std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<unsigned long long>(i) * 1009ULL +
                      static_cast<unsigned long long>(mirrored) + 0x5bd1e995ULL);
  auto scale_travel = [&seq](double k) {
    if (seq.frames.empty()) return;
    const Eigen::Vector3d first = seq.frames[0].translation;
    for (Pose& f : seq.frames) f.translation = first + k * (f.translation - first);
  };
  auto round3 = [](double x) { return std::round(x * 1000) / 1000; };
  if (o.bodies == BodyFamily::proportions) {
    const BodyProportions b = draw_proportions(rng);
    scale_travel(b.stature * b.leg);
    imu = synthesize_imus(proportioned_body(body, b), seq, kFps);
    return {{"stature", round3(b.stature)}, {"arm", round3(b.arm)}, {"leg", round3(b.leg)}, {"girth", round3(b.girth)}};
  }
  seq.betas = draw_shape(body, rng);
  scale_travel(leg_length_ratio(body, seq.betas));
  imu = synthesize_imus(body, seq, kFps);
  nlohmann::ordered_json betas = nlohmann::ordered_json::array();
  for (Eigen::Index b = 0; b < seq.betas.size(); ++b) betas.push_back(round3(seq.betas[b]));
  return {{"betas", betas}};
}

// Clip i's sequences (itself, then its mirror), or none for a clip under 3 frames. Its headings are drawn from a
// generator seeded by (seed, i, mirrored): every shard draws what one run draws.
std::optional<std::vector<SequenceFloats>> synthesize_clip(const BodyModel& body, const SynthOptions& o,
                                                           const SynthPlan& p, std::size_t i) {
  const std::string path = p.clips[i].string();
  const Motion m = read_amass_motion(path);
  if (m.frame_count() < 3) return std::nullopt;  // a second difference needs three frames
  std::vector<SequenceFloats> out;
  for (int mirrored = 0; mirrored <= (p.mirror ? 1 : 0); ++mirrored) {
    std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<unsigned long long>(i) * 1009ULL +
                        static_cast<unsigned long long>(mirrored));
    std::uniform_real_distribution<double> random_turn(0.0, 2 * M_PI),
        calibration_error(-o.heading_error_deg * M_PI / 180, o.heading_error_deg * M_PI / 180);
    Motion seq = mirrored ? mirror_motion(m) : m;
    double yaw = 0.0;  // the turn applied (radians)
    if (o.heading == HeadingMode::random) yaw = random_turn(rng);
    if (o.heading == HeadingMode::calibrated) yaw = -facing_angle(seq, 0) + calibration_error(rng);
    if (yaw != 0.0) seq = rotate_heading(seq, yaw);
    const Motion targets = resample(seq, kFps);
    ImuSequence imu;
    nlohmann::ordered_json body_info;
    if (p.recorded) {
      imu = read_recorded_imus(o.imu_dir, o.motions_dir, path, kFps, targets.frame_count());
      turn_imus(imu, yaw);
    } else if (o.bodies == BodyFamily::fixed) {
      imu = synthesize_imus(body, seq, kFps);
    } else {
      body_info = synthesize_on_drawn_body(body, o, i, mirrored, seq, imu);
    }
    nlohmann::ordered_json info = {{"source", fs::relative(p.clips[i], o.motions_dir).string()},
                                   {"subject", p.subject_of(p.clips[i], o.motions_dir)},
                                   {"mirrored", mirrored == 1},
                                   {"heading_deg", yaw * 180 / M_PI}};
    if (!body_info.is_null()) info["body"] = body_info;
    out.push_back(sequence_floats(imu, targets, info));
  }
  return out;
}

// A shard's clip, kept until the merge: OUT/.synth-parts/clip-NNNNNNN.npz (its sequences' floats, meta: the
// run's digest, the clip, its sequences' info; no sequences = skipped).
fs::path part_path(const fs::path& parts, std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "clip-%07zu.npz", i);
  return parts / name;
}

NpyArray bytes_array(const std::string& text) {
  return NpyArray::from_bytes(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
                              {static_cast<std::int64_t>(text.size())});
}

void write_part(const fs::path& file, const std::string& digest, const std::string& clip,
                const std::optional<std::vector<SequenceFloats>>& seqs) {
  NpzArchive a;
  nlohmann::ordered_json meta = {{"run", digest}, {"clip", clip}, {"skipped", !seqs}};
  meta["sequences"] = nlohmann::ordered_json::array();
  if (seqs)
    for (std::size_t k = 0; k < seqs->size(); ++k) {
      const SequenceFloats& q = (*seqs)[k];
      const std::string n = std::to_string(k);
      a["acc" + n] = NpyArray::from_floats(q.acc, {q.frames, kLocationCount, 3});
      a["ori" + n] = NpyArray::from_floats(q.ori, {q.frames, kLocationCount, 9});
      a["pose" + n] = NpyArray::from_floats(q.pose, {q.frames, 72});
      a["trans" + n] = NpyArray::from_floats(q.trans, {q.frames, 3});
      meta["sequences"].push_back(q.info);
    }
  a["meta"] = bytes_array(meta.dump());
  write_npz(file.string(), a, /*compress=*/false);
}

std::vector<float> floats(const NpyArray& a, const fs::path& file) {
  if (a.dtype != DType::f32) throw InputError(file.string() + ": damaged (an array is not float32)");
  std::vector<float> v(a.bytes.size() / sizeof(float));
  std::memcpy(v.data(), a.bytes.data(), v.size() * sizeof(float));
  return v;
}

// The part back; InputError naming it for a part of another run or a damaged one.
std::optional<std::vector<SequenceFloats>> read_part(const fs::path& file, const std::string& digest) {
  try {
    const NpzArchive a = read_npz(file.string());
    const std::vector<std::uint8_t>& m = a.at("meta").bytes;
    const nlohmann::ordered_json meta = nlohmann::ordered_json::parse(std::string(m.begin(), m.end()));  // keys in order
    if (meta.at("run").get<std::string>() != digest)
      throw InputError(file.string() + ": a part of another run (its motions, body or options differ from these; "
                       "nothing merged)");
    if (meta.at("skipped").get<bool>()) return std::nullopt;
    std::vector<SequenceFloats> out;
    for (std::size_t k = 0; k < meta.at("sequences").size(); ++k) {
      const std::string n = std::to_string(k);
      SequenceFloats q;
      q.acc = floats(a.at("acc" + n), file);
      q.ori = floats(a.at("ori" + n), file);
      q.pose = floats(a.at("pose" + n), file);
      q.trans = floats(a.at("trans" + n), file);
      q.frames = static_cast<long>(q.trans.size() / 3);
      q.info = meta["sequences"][k];
      out.push_back(std::move(q));
    }
    return out;
  } catch (const nlohmann::json::exception& x) {
    throw InputError(file.string() + ": damaged (" + std::string(x.what()) + ")");
  } catch (const std::out_of_range&) {
    throw InputError(file.string() + ": damaged (an array is missing)");
  }
}

}  // namespace

SynthSummary synthesize_dataset(const BodyModel& body, const SynthOptions& o,
                                const std::function<void(int, int, long)>& progress) {
  const SynthPlan p = plan_synthesis(body, o);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw InputError(o.out_dir + ": cannot create the folder");
  const fs::path out(o.out_dir), staging = out / ".synth-staging", parts = out / ".synth-parts";
  const bool sharded = o.shards > 1 || o.merge;
  SynthSummary summary;
  if (sharded && !o.merge) {  // this shard's clips into parts, then its marker; the last shard merges
    ensure_directory(parts.string());
    // A rerun of this shard: its marker of an earlier try goes first, so no merge counts it before it is done.
    fs::remove(parts / ("done-" + std::to_string(o.shard) + "-of-" + std::to_string(o.shards)), ec);
    int done = 0;
    for (std::size_t i = 0; i < p.clips.size(); ++i) {
      if (static_cast<int>(i % o.shards) != o.shard - 1) continue;
      write_part(part_path(parts, i), p.digest, fs::relative(p.clips[i], o.motions_dir).string(),
                 synthesize_clip(body, o, p, i));
      ++done;
      if (progress) progress(done, static_cast<int>((p.clips.size() + o.shards - o.shard) / o.shards), -1);
    }
    write_text_file((parts / ("done-" + std::to_string(o.shard) + "-of-" + std::to_string(o.shards))).string(),
                    p.digest + "\n");
  }
  // The merge (or a whole run): one process at a time per folder.
  std::optional<FileLock> lock = FileLock::try_acquire((out / ".synth.lock").string());
  if (!lock) {
    if (sharded && !o.merge) lock.emplace(FileLock::acquire((out / ".synth.lock").string()));  // another shard merging
    else throw InputError(o.out_dir + ": another `imuposer synth` is writing this folder (wait for it to finish)");
  }
  // The dataset of these inputs is written already: its manifest says so.
  const auto merged_already = [&] {
    try {
      const nlohmann::json m = nlohmann::json::parse(read_text_file((out / "manifest.json").string(), "manifest"));
      if (m.value("inputs", std::string()) != p.digest) return false;
      summary.complete = true;
      summary.shards = static_cast<int>(m["train"]["shards"].size() + m["val"]["shards"].size());
      summary.clips = m.value("clips", 0);
      summary.sequences = m.value("sequences", 0);
      summary.frames = m.value("frames", 0L);
      summary.train_subjects = m["train"]["subjects"].get<std::vector<std::string>>();
      summary.val_subjects = m["val"]["subjects"].get<std::vector<std::string>>();
      return true;
    } catch (const std::exception&) {
      return false;
    }
  };
  if (sharded) {
    // Every shard's marker, of this run: else (a shard) leave the merge to the last, or (--merge) say what is missing.
    int shards = o.shards;
    if (o.merge) {
      // N from the markers of this run (their text is its digest); markers of other runs are named below.
      shards = 0;
      std::string other;
      static const std::regex marker_name("done-([0-9]+)-of-([0-9]+)");
      for (const fs::directory_entry& e : fs::directory_iterator(parts, ec)) {
        const std::string n = e.path().filename().string();
        std::smatch m;
        if (!std::regex_match(n, m, marker_name) || m[2].length() > 7) continue;
        if (read_text_file(e.path().string(), "shard marker") != p.digest + "\n") {
          other = e.path().string();
          continue;
        }
        const int count = std::stoi(m[2]);
        if (shards != 0 && count != shards)
          throw InputError(e.path().string() + ": a shard of " + std::to_string(count) + ", another of this run's is one of " +
                           std::to_string(shards) + " (remove the parts of the older try)");
        shards = count;
      }
      if (shards == 0 && !other.empty())
        throw InputError(other + ": a shard of another run (its motions, body or options differ from these; nothing merged)");
      if (shards == 0) {  // already merged (the parts are removed after the manifest is written), or never sharded
        if (merged_already()) return summary;
        throw InputError(parts.string() + ": no shards to merge (run `synth --shard K/N` with the same flags first)");
      }
    }
    std::string missing;  // the first marker not there
    for (int k = 1; k <= shards; ++k) {
      const fs::path marker = parts / ("done-" + std::to_string(k) + "-of-" + std::to_string(shards));
      if (!fs::exists(marker, ec)) {
        if (missing.empty()) missing = marker.string() + ": missing (shard " + std::to_string(k) + " of " +
                                       std::to_string(shards) + " has not finished; nothing merged)";
        continue;
      }
      if (read_text_file(marker.string(), "shard marker") != p.digest + "\n") {
        if (!o.merge) {  // a stale marker its shard of this run will replace: not finished yet
          if (missing.empty()) missing = marker.string();
          continue;
        }
        throw InputError(marker.string() + ": a shard of another run (its motions, body or options differ from "
                         "these; nothing merged)");
      }
    }
    if (!missing.empty()) {
      if (merged_already()) return summary;  // by a shard that finished beside this one
      if (!o.merge) return summary;          // not complete: the last shard merges
      throw InputError(missing);
    }
  }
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
  for (const auto& s : p.subjects) (p.val.count(s) ? summary.val_subjects : summary.train_subjects).push_back(s);
  ShardWriter train(staging.string(), "train", o.shard_frames), valw(staging.string(), "val", o.shard_frames);
  for (std::size_t i = 0; i < p.clips.size(); ++i) {
    const std::optional<std::vector<SequenceFloats>> seqs =
        sharded ? read_part(part_path(parts, i), p.digest) : synthesize_clip(body, o, p, i);
    if (!seqs) {  // skipped, listed in the manifest
      summary.skipped.push_back(fs::relative(p.clips[i], o.motions_dir).string());
    } else {
      ShardWriter& w = p.val.count(p.subject_of(p.clips[i], o.motions_dir)) ? valw : train;
      for (const SequenceFloats& q : *seqs) {
        summary.frames += w.add(q);
        ++summary.sequences;
      }
      ++summary.clips;
    }
    if (progress && !sharded) progress(static_cast<int>(i + 1), static_cast<int>(p.clips.size()), summary.frames);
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
      {"mirror", p.mirror},
      {"imus", p.recorded ? "recorded" : "virtual"},
      {"heading", heading_mode_name(o.heading)},
      {"heading_error_deg", o.heading == HeadingMode::calibrated ? o.heading_error_deg : 0.0},
      {"bodies", {{"family", body_family_name(p.recorded ? BodyFamily::fixed : o.bodies)}, {"seed", o.seed}}},
      {"inputs", p.digest}};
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
  if (sharded) fs::remove_all(parts, ec);  // merged
  summary.complete = true;
  return summary;  // remove_on_failure removes the (now empty) staging folder
}

}  // namespace imuposer
