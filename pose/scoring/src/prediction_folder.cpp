#include "imuposer/scoring/prediction_folder.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>

#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/motion/prediction_file.h"
#include "imuposer/motion/resample_grid.h"
#include "imuposer/scoring/metrics.h"
#include "imuposer/scoring/model_input.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {

constexpr const char* kExtensions[] = {".npz", ".npy", ".pt"};

bool is_combination_name(const std::string& s) {
  for (const LocationSet& c : supported_combinations())
    if (c.name() == s) return true;
  return false;
}

// SEQ of a motion file: its path below `motions_dir` without ".npz".
std::string sequence_of(const std::string& motions_dir, const std::string& clip) {
  fs::path rel = fs::path(clip).lexically_relative(motions_dir);
  if (rel.empty() || rel.native().rfind("..", 0) == 0) rel = fs::path(clip).filename();  // a single file given
  return (rel.parent_path() / rel.stem()).generic_string();
}

}  // namespace

std::string prediction_path(const std::string& dir, const std::string& seq, const std::string& label) {
  std::string found;
  std::error_code ec;
  for (const char* ext : kExtensions) {
    const fs::path p = fs::path(dir) / seq / (label + ext);
    if (!fs::exists(fs::symlink_status(p, ec))) continue;
    if (!found.empty())
      throw InputError(found + " and " + p.string() + ": two predictions of " + seq + " × " + label +
                       " (keep one)");
    found = p.string();
  }
  return found;
}

std::vector<std::string> other_prediction_labels(const std::string& dir, const std::string& seq) {
  static const std::regex plain("[A-Za-z0-9_.-]+");
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path folder = fs::path(dir) / seq;
  if (!fs::is_directory(folder, ec)) return out;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    const std::string ext = lower_extension(e.path());
    if (std::find(std::begin(kExtensions), std::end(kExtensions), ext) == std::end(kExtensions)) continue;
    const std::string label = e.path().stem().string();
    if (is_combination_name(label)) continue;
    if (!std::regex_match(label, plain))
      throw InputError(e.path().string() + ": '" + label +
                       "' is neither a combination name nor a sensor-set label (letters, digits, _ . -)");
    if (std::find(out.begin(), out.end(), label) == out.end()) out.push_back(label);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Motion read_prediction_at_model_rate(const std::string& path, double fps, long truth_frames) {
  Motion m = read_prediction(path);
  if (lower_extension(path) != ".npz") {  // .npy/.pt carry no rate: the one given is theirs
    check_frame_rate(fps, path + ": the prediction rate");
    m.fps = fps;
  }
  const double rate = m.fps;
  const long given = m.frame_count();
  if (rate != kModelFps) m = resample(m, kModelFps);
  const long n = m.frame_count();
  const bool rounding = rate != kModelFps && std::abs(n - truth_frames) <= 1;
  if (n != truth_frames && !rounding)
    throw InputError(path + ": " + std::to_string(n) + " frames at 25 Hz" +
                     (rate != kModelFps ? " (resampled from " + std::to_string(given) + " at " +
                                              std::to_string(static_cast<int>(std::lround(rate))) + " Hz)"
                                        : std::string()) +
                     ", but its motion has " + std::to_string(truth_frames) + " (a prediction of another clip, or "
                     "--pred-fps wrong?)");
  if (n > truth_frames) m.frames.resize(static_cast<std::size_t>(truth_frames));
  while (m.frame_count() < truth_frames) m.frames.push_back(m.frames.back());
  for (Pose& p : m.frames) p.translation.setZero();  // pose only: the metrics are root-relative
  return m;
}

namespace {

// What a method predicts for one motion: `combination(seq, combo, truth)` (nullopt: missing) and the other
// sets' labels and predictions of that motion.
struct MethodSource {
  std::function<std::optional<Motion>(const std::string&, const LocationSet&, const Motion&)> combination;
  std::function<std::vector<std::string>(const std::string&)> other_labels;
  std::function<Motion(const std::string&, const std::string&, const Motion&)> other;
};

// Every motion below `motions_dir` framed as `heading` and resampled to 25 Hz, scored against what `source`
// predicts for it. `found` counts the predictions scored.
EvalResults score_method(const BodyModel& body, const std::string& motions_dir, HeadingMode heading,
                         const std::vector<LocationSet>& combinations, const MethodSource& source,
                         const std::function<void(int, int)>& progress, long& found) {
  const std::vector<std::string> clips = list_motions(motions_dir);
  std::map<std::string, std::vector<PoseErrors>> per_combo, per_other;
  EvalResults r;
  const int total = static_cast<int>(clips.size() * combinations.size());
  int done = 0;
  found = 0;
  for (const std::string& clip : clips) {
    const std::string seq = sequence_of(motions_dir, clip);
    const Motion recorded = read_amass_motion(clip);
    const Motion framed = framed_as(recorded, heading);
    if (framed.frame_count() < 3) {  // as `eval` skips it
      done += static_cast<int>(combinations.size());
      continue;
    }
    const Motion truth = resample(framed, kModelFps);
    bool any = false;
    for (const LocationSet& c : combinations) {
      if (const std::optional<Motion> p = source.combination(seq, c, truth)) {
        per_combo[c.name()].push_back(pose_errors(body, *p, truth));
        any = true;
        ++found;
      } else {
        r.missing.push_back(seq + "/" + c.name());
      }
      if (progress) progress(++done, total);
    }
    if (source.other_labels)
      for (const std::string& label : source.other_labels(seq)) {
        per_other[label].push_back(pose_errors(body, source.other(seq, label, truth), truth));
        any = true;
        ++found;
      }
    if (any) {
      ++r.sequences;
      r.frames += truth.frame_count();
    }
  }
  std::vector<LocationSet> scored;
  for (const LocationSet& c : combinations)
    if (per_combo.count(c.name())) scored.push_back(c);
  aggregate_results(per_combo, scored, r);
  for (const auto& [label, v] : per_other) r.other_sets[label] = mean_errors(v);
  return r;
}

}  // namespace

EvalResults evaluate_predictions(const BodyModel& body, const PredictionEvalOptions& o,
                                 const std::function<void(int, int)>& progress) {
  std::error_code ec;
  if (!fs::is_directory(o.predictions_dir, ec)) throw InputError(o.predictions_dir + ": no such folder");
  const std::vector<std::string> clips = list_motions(o.motions_dir);
  if (o.combinations.empty()) throw InputError("no location combinations to evaluate");
  require_distinct(o.combinations, "evaluation");
  // Before any work: a folder holding nothing for these motions is named at once.
  bool any_file = false;
  for (std::size_t i = 0; i < clips.size() && !any_file; ++i) {
    const std::string seq = sequence_of(o.motions_dir, clips[i]);
    for (const LocationSet& c : o.combinations)
      any_file = any_file || !prediction_path(o.predictions_dir, seq, c.name()).empty();
    any_file = any_file || !other_prediction_labels(o.predictions_dir, seq).empty();
  }
  if (!any_file)
    throw InputError(o.predictions_dir + ": no prediction for any motion of " + o.motions_dir +
                     " (expected DIR/SEQ/COMBO.npz|npy|pt, e.g. " + o.predictions_dir + "/" +
                     sequence_of(o.motions_dir, clips.front()) + "/lw_rp_h.npy)");
  MethodSource files;
  files.combination = [&](const std::string& seq, const LocationSet& c, const Motion& truth) -> std::optional<Motion> {
    const std::string p = prediction_path(o.predictions_dir, seq, c.name());
    if (p.empty()) return std::nullopt;
    return read_prediction_at_model_rate(p, o.prediction_fps, truth.frame_count());
  };
  files.other_labels = [&](const std::string& seq) { return other_prediction_labels(o.predictions_dir, seq); };
  files.other = [&](const std::string& seq, const std::string& label, const Motion& truth) {
    return read_prediction_at_model_rate(prediction_path(o.predictions_dir, seq, label), o.prediction_fps,
                                         truth.frame_count());
  };
  long found = 0;
  EvalResults r = score_method(body, o.motions_dir, o.truth_heading, o.combinations, files, progress, found);
  if (found == 0)  // every file found belongs to a motion too short to score
    throw InputError(o.predictions_dir + ": no prediction of a motion with 3 frames or more in " + o.motions_dir);
  return r;
}

EvalResults evaluate_constant_pose(const BodyModel& body, const Pose& pose, const std::string& motions_dir,
                                   HeadingMode truth_heading, const std::vector<LocationSet>& combinations,
                                   const std::function<void(int, int)>& progress) {
  if (combinations.empty()) throw InputError("no location combinations to evaluate");
  require_distinct(combinations, "evaluation");
  MethodSource constant;
  constant.combination = [&](const std::string&, const LocationSet&, const Motion& truth) -> std::optional<Motion> {
    Motion m;
    m.fps = kModelFps;
    m.frames.assign(static_cast<std::size_t>(truth.frame_count()), pose);
    return m;
  };
  long found = 0;
  return score_method(body, motions_dir, truth_heading, combinations, constant, progress, found);
}

}  // namespace imuposer
