#include "imuposer/model/evaluation_shards.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <regex>

#include "imuposer/body/body_digest.h"
#include "imuposer/core/digest.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_lock.h"
#include "imuposer/core/text_file.h"
#include "imuposer/model/model_digest.h"
#include "imuposer/scoring/results.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {


void digest_noise(Digest& d, const DeviceNoise& n) {
  for (const double v : {n.acc_white_noise, n.acc_bias, n.tilt_noise_deg, n.heading_drift_deg_per_min,
                         n.misalignment_deg, n.timestamp_jitter_ms, n.drop_rate, n.max_rate_hz})
    d.number(v);
}

std::string shard_name(int shard, int shards) {
  return "shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".json";
}

nlohmann::json record_json(const ClipEvaluation& e) {
  nlohmann::json j;
  j["index"] = e.index;
  j["clip"] = e.clip;
  j["skipped"] = e.skipped;
  j["frames"] = e.frames;
  j["errors"] = nlohmann::json::array();
  for (const PoseErrors& p : e.errors) j["errors"].push_back(nlohmann::json::parse(pose_errors_json(p)));
  return j;
}

}  // namespace

std::string eval_parts_dir(const std::string& out) { return out + ".parts"; }

std::string eval_run_digest(const PoseModel& model, const BodyModel& body, const EvalOptions& o,
                            const std::string& model_path) {
  Digest d;
  d.text("eval/1");
  d.text(model_digest(model, model_path));
  d.text(body_digest(body));
  for (const std::string& clip : list_motions(o.motions_dir)) {
    digest_file_facts(d, clip, o.motions_dir);
    if (!o.imu_dir.empty())
      digest_file_facts(d, (fs::path(o.imu_dir) / fs::path(clip).lexically_relative(o.motions_dir)).string(), o.imu_dir);
  }
  d.text(o.imu_dir.empty() ? "virtual" : "recorded");
  for (const LocationSet& c : o.combinations) d.text(c.name());
  d.text(std::string(o.online ? "online" : "offline") + (o.refine ? "/refine" : "/raw"));
  if (o.refine)
    for (const double v : {static_cast<double>(o.refinement.iterations), o.refinement.prior_weight,
                           o.refinement.damping, o.refinement.smoothing_weight})
      d.number(v);
  if (o.placement) {
    d.text("placement");
    d.bytes(&o.seed, sizeof o.seed);
    d.text(o.placement_model.json());
  }
  if (o.noise) {
    d.text("noise");
    d.bytes(&o.seed, sizeof o.seed);
    digest_noise(d, o.noise_model.phone);
    digest_noise(d, o.noise_model.watch);
    digest_noise(d, o.noise_model.earbuds);
  }
  return d.hex();
}

void write_eval_shard(const std::string& parts_dir, const std::string& digest, int shard, int shards,
                      const std::vector<ClipEvaluation>& records) {
  ensure_directory(parts_dir);
  nlohmann::json j;
  j["run"] = digest;
  j["shard"] = shard;
  j["shards"] = shards;
  j["records"] = nlohmann::json::array();
  for (const ClipEvaluation& e : records) j["records"].push_back(record_json(e));
  write_text_file((fs::path(parts_dir) / shard_name(shard, shards)).string(), j.dump() + "\n");
}

std::optional<EvalResults> merge_eval_shards(const std::string& parts_dir, const std::string& digest,
                                             const EvalOptions& o, int count) {
  const bool require_all = count == 0;
  std::error_code ec;
  if (!fs::is_directory(parts_dir, ec))
    throw InputError(parts_dir + ": no shards to merge (run `eval --shard K/N` with the same --out first)");
  const FileLock lock = FileLock::acquire((fs::path(parts_dir) / ".merge.lock").string());
  static const std::regex name("shard-([0-9]+)-of-([0-9]+)\\.json");
  int shards = count;
  std::string first, other;  // a file of this run's N; one of another run
  for (const fs::directory_entry& e : fs::directory_iterator(parts_dir, ec)) {
    if (count != 0) break;  // a shard's own count: other runs' files do not matter
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (!std::regex_match(file, m, name) || m[2].length() > 7) continue;
    std::string run;
    try {
      run = nlohmann::json::parse(read_text_file(e.path().string(), "eval shard")).at("run").get<std::string>();
    } catch (const nlohmann::json::exception&) {
      throw InputError(e.path().string() + ": damaged (run that shard again)");
    }
    if (run != digest) {  // another run's (an earlier N, other inputs): named only when nothing is of this run
      other = e.path().string();
      continue;
    }
    const int n = std::stoi(m[2]);
    if (shards != 0 && n != shards)
      throw InputError(e.path().string() + ": a shard of " + std::to_string(n) + ", but " + first + " is one of " +
                       std::to_string(shards) + " (two tries of this run with other shard counts: remove the older)");
    shards = n;
    if (first.empty()) first = e.path().string();
  }
  if (shards == 0 && !other.empty())
    throw InputError(other + ": a shard of another run (its model, motions, body or options differ from these; "
                     "nothing merged)");
  if (shards == 0) throw InputError(parts_dir + ": no shards to merge (run `eval --shard K/N` with the same --out first)");
  std::vector<ClipEvaluation> all;
  for (int k = 1; k <= shards; ++k) {
    const fs::path file = fs::path(parts_dir) / shard_name(k, shards);
    if (!fs::is_regular_file(file, ec)) {
      if (!require_all) return std::nullopt;
      throw InputError(file.string() + ": missing (shard " + std::to_string(k) + " of " + std::to_string(shards) +
                       " has not finished; nothing merged)");
    }
    try {
      const nlohmann::json j = nlohmann::json::parse(read_text_file(file.string(), "eval shard"));
      if (j.at("run").get<std::string>() != digest) {
        if (!require_all) return std::nullopt;  // a stale file its shard of this run will replace
        throw InputError(file.string() + ": a shard of another run (its model, motions, body or options differ from "
                         "these; nothing merged)");
      }
      for (const nlohmann::json& r : j.at("records")) {
        ClipEvaluation e;
        e.index = r.at("index").get<int>();
        e.clip = r.at("clip").get<std::string>();
        e.skipped = r.at("skipped").get<bool>();
        e.frames = r.at("frames").get<long>();
        for (const nlohmann::json& p : r.at("errors"))
          e.errors.push_back(parse_pose_errors_json(p.dump(), file.string()));
        if (!e.skipped && e.errors.size() != o.combinations.size())
          throw InputError(file.string() + ": " + e.clip + " has " + std::to_string(e.errors.size()) +
                           " combinations, the run " + std::to_string(o.combinations.size()));
        all.push_back(std::move(e));
      }
    } catch (const nlohmann::json::exception& x) {
      throw InputError(file.string() + ": damaged (" + std::string(x.what()) + "; run that shard again)");
    }
  }
  std::sort(all.begin(), all.end(), [](const ClipEvaluation& a, const ClipEvaluation& b) { return a.index < b.index; });
  const std::size_t clips = list_motions(o.motions_dir).size();
  for (std::size_t i = 0; i < all.size() || i < clips; ++i)
    if (i >= all.size() || all[i].index != static_cast<int>(i) || all.size() != clips)
      throw InputError(parts_dir + ": the shards hold " + std::to_string(all.size()) + " motions, the run " +
                       std::to_string(clips) + " (nothing merged)");
  return aggregate_clip_evaluations(all, o);
}

}  // namespace imuposer
