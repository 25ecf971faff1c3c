#include "imuposer/model/evaluation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "imuposer/model/eigen_pose_network.h"
#include "imuposer/pose/error.h"
#include "imuposer/pose/text_file.h"
#include "imuposer/model/refinement.h"
#include "imuposer/pose/imu_synthesis.h"

namespace imuposer {
namespace fs = std::filesystem;

EvalResults evaluate_model(const PoseModel& model, const BodyModel& body, const EvalOptions& o,
                           const std::function<void(int, int)>& progress) {
  std::error_code ec;
  if (!fs::is_directory(o.motions_dir, ec)) throw InputError(o.motions_dir + ": no such folder");
  std::vector<fs::path> clips;
  for (const auto& e : fs::recursive_directory_iterator(o.motions_dir))
    if (e.is_regular_file() && e.path().extension() == ".npz") clips.push_back(e.path());
  std::sort(clips.begin(), clips.end());
  if (clips.empty()) throw InputError(o.motions_dir + ": no .npz motions found");
  if (o.combinations.empty()) throw InputError("no location combinations to evaluate");
  require_distinct(o.combinations, "evaluation");
  std::map<std::string, std::vector<PoseErrors>> per_combo;
  // Online: the exact-window Eigen path (what a live system runs; equal to libtorch within 1e-4 and
  // ~10× faster per window) where the weights are known, libtorch's batched windows otherwise.
  std::unique_ptr<EigenPoseNetwork> eigen;
  if (o.online && !model.is_torchscript()) eigen = std::make_unique<EigenPoseNetwork>(model);
  const auto online = [&](const ModelMatrix& in) {
    if (!eigen) return model.predict_online(in, o.batch);
    ModelMatrix out(in.rows(), kModelOutputWidth);
    for (Eigen::Index t = 0; t < in.rows(); ++t) {
      const Eigen::Index first = std::max<Eigen::Index>(0, t + 1 - kModelWindowFrames);
      out.row(t) = eigen->last_frame(in.middleRows(first, t + 1 - first)).transpose();
    }
    return out;
  };
  EvalResults r;
  r.online = o.online;
  r.refined = o.refine;
  r.noise = o.noise;
  int clip_index = -1;
  const int total = static_cast<int>(clips.size() * o.combinations.size());
  int done = 0;
  for (const fs::path& clip : clips) {
    ++clip_index;
    const Motion m = read_amass_motion(clip.string());
    if (m.frame_count() < 3) {
      done += static_cast<int>(o.combinations.size());
      continue;  // too short for IMU synthesis (as in `synth`)
    }
    const ImuSequence imu = synthesize_imus(body, m, kModelFps);
    const Motion truth = resample(m, kModelFps);
    ++r.sequences;
    r.frames += truth.frame_count();
    for (std::size_t k = 0; k < o.combinations.size(); ++k) {
      const LocationSet& c = o.combinations[k];
      ImuSequence seen = imu;
      if (o.noise) {
        std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<unsigned long long>(clip_index) * 1009ULL + k);
        apply_device_noise(seen, draw_arrangement(c, rng), o.noise_model, rng);
      }
      const ModelMatrix in = model_input(seen, c, model.acc_scale());
      const ModelMatrix out = o.online ? online(in) : model.predict_offline(in);
      Motion pred;
      pred.fps = kModelFps;
      pred.frames = poses_from_model_output(out);
      if (o.refine) refine_poses(pred.frames, seen, c);
      per_combo[c.name()].push_back(pose_errors(body, pred, truth));
      if (progress) progress(++done, total);
    }
  }
  aggregate_results(per_combo, o.combinations, r);
  return r;
}

void aggregate_results(const std::map<std::string, std::vector<PoseErrors>>& per_combo, const std::vector<LocationSet>& combinations,
                       EvalResults& r) {
  std::map<int, std::vector<PoseErrors>> per_count;
  for (const LocationSet& c : combinations) {
    const auto it = per_combo.find(c.name());
    r.combinations[c.name()] = mean_errors(it == per_combo.end() ? std::vector<PoseErrors>{} : it->second);
    per_count[c.size()].push_back(r.combinations[c.name()]);
  }
  for (const CombinationGroup& g : combination_groups()) {
    std::vector<PoseErrors> members;
    for (const LocationSet& c : g.combinations)
      if (r.combinations.count(c.name())) members.push_back(r.combinations[c.name()]);
    if (!members.empty()) r.groups[g.name] = mean_errors(members);
  }
  for (const auto& [n, v] : per_count) r.devices[std::to_string(n)] = mean_errors(v);
}

namespace {
nlohmann::ordered_json to_json(const PoseErrors& e) {
  nlohmann::ordered_json j;
  j["mpjre_deg"] = e.mpjre_deg;
  j["mpjpe_cm"] = e.mpjpe_cm;
  j["mpjve_cm"] = e.mpjve_cm;
  j["jitter"] = e.jitter;
  j["mpjve_cm_sd"] = e.mpjve_cm_sd;
  j["frames"] = e.frames;
  j["regions_mpjpe_cm"] = e.region_mpjpe_cm;
  j["regions_mpjve_cm"] = e.region_mpjve_cm;
  return j;
}

PoseErrors from_json(const nlohmann::json& j, const std::string& what) {
  PoseErrors e;
  try {
    e.mpjre_deg = j.at("mpjre_deg").get<double>();
    e.mpjpe_cm = j.at("mpjpe_cm").get<double>();
    e.mpjve_cm = j.at("mpjve_cm").get<double>();
    e.jitter = j.at("jitter").get<double>();
    e.mpjve_cm_sd = j.value("mpjve_cm_sd", 0.0);
    e.frames = j.value("frames", 0L);
    e.region_mpjpe_cm = j.value("regions_mpjpe_cm", std::map<std::string, double>{});
    e.region_mpjve_cm = j.value("regions_mpjve_cm", std::map<std::string, double>{});
  } catch (const nlohmann::json::exception& x) {
    throw InputError(what + ": " + std::string(x.what()));
  }
  return e;
}
}  // namespace

std::string pose_errors_json(const PoseErrors& e) { return to_json(e).dump(2); }

PoseErrors parse_pose_errors_json(const std::string& text, const std::string& what) {
  try {
    return from_json(nlohmann::json::parse(text), what);
  } catch (const nlohmann::json::parse_error& x) {
    throw InputError(what + ": not valid JSON (" + std::string(x.what()) + ")");
  }
}

EvalResults parse_results_json(const std::string& text, const std::string& what) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& x) {
    throw InputError(what + ": not valid JSON (" + std::string(x.what()) + ")");
  }
  EvalResults r;
  for (const char* key : {"combinations", "groups", "devices"})
    if (!j.is_object() || !j.contains(key) || !j[key].is_object()) throw InputError(what + ": missing key '" + key + "' (not a results.json?)");
  for (const auto& [k, v] : j["combinations"].items()) r.combinations[k] = from_json(v, what + ":combinations." + k);
  for (const auto& [k, v] : j["groups"].items()) r.groups[k] = from_json(v, what + ":groups." + k);
  for (const auto& [k, v] : j["devices"].items()) r.devices[k] = from_json(v, what + ":devices." + k);
  r.sequences = j.value("sequences", 0);
  r.frames = j.value("frames", 0L);
  r.online = j.value("mode", std::string("offline")) == "online";
  r.refined = j.value("refined", false);
  r.noise = j.value("noise", false);
  return r;
}

std::string results_json(const EvalResults& r) {
  nlohmann::ordered_json j;
  for (const char* key : {"combinations", "groups", "devices"}) j[key] = nlohmann::ordered_json::object();
  for (const auto& [k, v] : r.combinations) j["combinations"][k] = to_json(v);
  for (const auto& [k, v] : r.groups) j["groups"][k] = to_json(v);
  for (const auto& [k, v] : r.devices) j["devices"][k] = to_json(v);
  j["sequences"] = r.sequences;
  j["frames"] = r.frames;
  j["mode"] = r.online ? "online" : "offline";
  j["refined"] = r.refined;
  j["noise"] = r.noise;
  j["units"] = {{"mpjre_deg", "degrees"}, {"mpjpe_cm", "cm"}, {"mpjve_cm", "cm"}, {"jitter", "10^2 m/s^3"}};
  return j.dump(2);
}

void write_results_json(const EvalResults& r, const std::string& path) { write_text_file(path, results_json(r) + "\n"); }

}  // namespace imuposer
