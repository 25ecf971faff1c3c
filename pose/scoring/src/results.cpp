#include "imuposer/scoring/results.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"

namespace imuposer {

void aggregate_results(const std::map<std::string, std::vector<PoseErrors>>& per_combo,
                       const std::vector<LocationSet>& combinations, EvalResults& r) {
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
  compute_device_use(r);
}

void compute_device_use(EvalResults& r) {
  // The limb each location's device sits on (its bone: kSiteOrientationJoints, as metrics.h scores it).
  static const std::array<const char*, kLocationCount> kRegion = {"left_arm", "right_arm", "left_leg", "right_leg",
                                                                  "head"};
  std::vector<std::pair<LocationSet, const PoseErrors*>> scored;
  for (const auto& [combo, e] : r.combinations) {
    try {
      scored.emplace_back(parse_location_set(combo), &e);
    } catch (const InputError&) {
      // not a combination name: left out of device use
    }
  }
  auto mean = [](double sum, int count) { return count ? sum / count : NAN; };
  r.device_use.clear();
  for (int l = 0; l < kLocationCount; ++l) {
    const std::string name = kLocationNames[l];
    DeviceUse u;
    u.bone = std::string(kSmplJointNames[kSiteOrientationJoints[l]]);
    u.region = kRegion[l];
    double bone[2] = {0, 0}, region[2] = {0, 0};
    int bones[2] = {0, 0}, regions[2] = {0, 0};
    for (const auto& [set, e] : scored) {
      const int present = set.has(static_cast<Location>(l)) ? 1 : 0;
      (present ? u.combinations_present : u.combinations_absent) += 1;
      if (const auto it = e->bone_rotation_deg.find(name); it != e->bone_rotation_deg.end()) {
        bone[present] += it->second;
        ++bones[present];
      }
      if (const auto it = e->region_mpjve_cm.find(u.region); it != e->region_mpjve_cm.end()) {
        region[present] += it->second;
        ++regions[present];
      }
    }
    u.bone_rotation_deg_present = mean(bone[1], bones[1]);
    u.bone_rotation_deg_absent = mean(bone[0], bones[0]);
    u.region_mpjve_cm_present = mean(region[1], regions[1]);
    u.region_mpjve_cm_absent = mean(region[0], regions[0]);
    r.device_use[name] = u;
  }
}

namespace {
nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json to_json(const PoseErrors& e) {
  nlohmann::ordered_json j;
  j["mpjre_deg"] = e.mpjre_deg;
  j["mpjpe_cm"] = e.mpjpe_cm;
  j["mpjve_cm"] = e.mpjve_cm;
  j["jitter"] = e.jitter;
  j["truth_jitter"] = e.truth_jitter;
  j["mpjve_cm_sd"] = e.mpjve_cm_sd;
  j["frames"] = e.frames;
  j["regions_mpjpe_cm"] = e.region_mpjpe_cm;
  j["regions_mpjve_cm"] = e.region_mpjve_cm;
  j["bone_rotation_deg"] = e.bone_rotation_deg;
  j["pelvis_rotation_deg"] = e.pelvis_rotation_deg;
  j["pelvis_yaw_deg"] = e.pelvis_yaw_deg;
  if (e.root.clips > 0) {
    const RootErrors& r = e.root;
    const auto n = [](double v) { return number_or_null(v); };
    nlohmann::ordered_json clips = nlohmann::ordered_json::array();
    for (const double v : r.clip_distance_error_pct) clips.push_back(n(v));
    j["root"] = {
        {"clips", r.clips},
        {"path_m", n(r.path_m)},
        {"displacement_1s_cm", n(r.displacement_1s_cm)},
        {"displacement_5s_cm", n(r.displacement_5s_cm)},
        {"distance_error_pct", n(r.distance_error_pct)},
        {"distance_error_pct_median", n(r.distance_error_pct_median)},
        {"foot_skating_cm_s", n(r.foot_skating_cm_s)},
        {"lowest_vertex_cm", n(r.lowest_vertex_cm)},
        {"lowest_vertex_min_cm", n(r.lowest_vertex_min_cm)},
        {"zero_translation",
         {{"displacement_1s_cm", n(r.zero_displacement_1s_cm)},
          {"displacement_5s_cm", n(r.zero_displacement_5s_cm)},
          {"distance_error_pct", 100.0},
          {"foot_skating_cm_s", n(r.zero_foot_skating_cm_s)}}},
        {"truth",
         {{"foot_skating_cm_s", n(r.truth_foot_skating_cm_s)}, {"lowest_vertex_cm", n(r.truth_lowest_vertex_cm)}}},
        {"windows_1s", r.windows_1s},
        {"windows_5s", r.windows_5s},
        {"contact_frames", r.contact_frames},
        {"frames", r.frames},
        {"clip_distance_error_pct", clips}};
  }
  return j;
}

nlohmann::ordered_json to_json(const DeviceUse& u) {
  nlohmann::ordered_json j;
  j["bone"] = u.bone;
  j["region"] = u.region;
  j["bone_rotation_deg"] = {{"present", number_or_null(u.bone_rotation_deg_present)},
                            {"absent", number_or_null(u.bone_rotation_deg_absent)}};
  j["region_mpjve_cm"] = {{"present", number_or_null(u.region_mpjve_cm_present)},
                          {"absent", number_or_null(u.region_mpjve_cm_absent)}};
  j["combinations"] = {{"present", u.combinations_present}, {"absent", u.combinations_absent}};
  return j;
}

// A number results.json wrote: null is NaN (written as null), so that what was written reads back as it was.
double number_at(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = j.at(key);
  return v.is_null() ? NAN : v.get<double>();
}

PoseErrors from_json(const nlohmann::json& j, const std::string& what) {
  PoseErrors e;
  try {
    e.mpjre_deg = number_at(j, "mpjre_deg");
    e.mpjpe_cm = number_at(j, "mpjpe_cm");
    e.mpjve_cm = number_at(j, "mpjve_cm");
    e.jitter = number_at(j, "jitter");
    e.truth_jitter = j.value("truth_jitter", 0.0);
    e.mpjve_cm_sd = j.value("mpjve_cm_sd", 0.0);
    e.frames = j.value("frames", 0L);
    e.region_mpjpe_cm = j.value("regions_mpjpe_cm", std::map<std::string, double>{});
    e.region_mpjve_cm = j.value("regions_mpjve_cm", std::map<std::string, double>{});
    e.bone_rotation_deg = j.value("bone_rotation_deg", std::map<std::string, double>{});
    e.pelvis_rotation_deg = j.value("pelvis_rotation_deg", 0.0);
    e.pelvis_yaw_deg = j.value("pelvis_yaw_deg", 0.0);
    if (j.contains("root")) {
      const nlohmann::json& r = j.at("root");
      RootErrors& o = e.root;
      o.clips = r.at("clips").get<int>();
      o.path_m = number_at(r, "path_m");
      o.displacement_1s_cm = number_at(r, "displacement_1s_cm");
      o.displacement_5s_cm = number_at(r, "displacement_5s_cm");
      o.distance_error_pct = number_at(r, "distance_error_pct");
      o.distance_error_pct_median = number_at(r, "distance_error_pct_median");
      o.foot_skating_cm_s = number_at(r, "foot_skating_cm_s");
      o.lowest_vertex_cm = number_at(r, "lowest_vertex_cm");
      o.lowest_vertex_min_cm = number_at(r, "lowest_vertex_min_cm");
      const nlohmann::json& z = r.at("zero_translation");
      o.zero_displacement_1s_cm = number_at(z, "displacement_1s_cm");
      o.zero_displacement_5s_cm = number_at(z, "displacement_5s_cm");
      o.zero_foot_skating_cm_s = number_at(z, "foot_skating_cm_s");
      o.truth_foot_skating_cm_s = number_at(r.at("truth"), "foot_skating_cm_s");
      o.truth_lowest_vertex_cm = number_at(r.at("truth"), "lowest_vertex_cm");
      o.windows_1s = r.at("windows_1s").get<long>();
      o.windows_5s = r.at("windows_5s").get<long>();
      o.contact_frames = r.at("contact_frames").get<long>();
      o.frames = r.at("frames").get<long>();
      for (const nlohmann::json& v : r.at("clip_distance_error_pct"))
        o.clip_distance_error_pct.push_back(v.is_null() ? NAN : v.get<double>());
    }
  } catch (const nlohmann::json::exception& x) {
    throw InputError(what + ": " + std::string(x.what()));
  }
  return e;
}
}  // namespace

std::string pose_errors_json(const PoseErrors& e) {
  return to_json(e).dump(2);
}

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
    if (!j.is_object() || !j.contains(key) || !j[key].is_object())
      throw InputError(what + ": missing key '" + key + "' (not a results.json?)");
  for (const auto& [k, v] : j["combinations"].items()) r.combinations[k] = from_json(v, what + ":combinations." + k);
  for (const auto& [k, v] : j["groups"].items()) r.groups[k] = from_json(v, what + ":groups." + k);
  for (const auto& [k, v] : j["devices"].items()) r.devices[k] = from_json(v, what + ":devices." + k);
  r.sequences = j.value("sequences", 0);
  r.frames = j.value("frames", 0L);
  r.online = j.value("mode", std::string("offline")) == "online";
  r.refined = j.value("refined", false);
  r.noise = j.value("noise", false);
  r.placement = j.value("placement", false);
  r.recorded_imus = j.value("imus", std::string("virtual")) == "recorded";
  if (j.contains("other_sets") && j["other_sets"].is_object())
    for (const auto& [k, v] : j["other_sets"].items()) r.other_sets[k] = from_json(v, what + ":other_sets." + k);
  if (j.contains("missing") && j["missing"].is_array())
    for (const auto& m : j["missing"])
      if (m.is_string()) r.missing.push_back(m.get<std::string>());
  compute_device_use(r);
  return r;
}

std::string results_json(const EvalResults& r) {
  nlohmann::ordered_json j;
  for (const char* key : {"combinations", "groups", "devices"}) j[key] = nlohmann::ordered_json::object();
  for (const auto& [k, v] : r.combinations) j["combinations"][k] = to_json(v);
  for (const auto& [k, v] : r.groups) j["groups"][k] = to_json(v);
  for (const auto& [k, v] : r.devices) j["devices"][k] = to_json(v);
  j["device_use"] = nlohmann::ordered_json::object();
  for (const auto& [k, v] : r.device_use) j["device_use"][k] = to_json(v);
  j["sequences"] = r.sequences;
  j["frames"] = r.frames;
  j["mode"] = r.online ? "online" : "offline";
  j["refined"] = r.refined;
  j["noise"] = r.noise;
  if (r.placement) j["placement"] = true;
  j["imus"] = r.recorded_imus ? "recorded" : "virtual";
  if (!r.other_sets.empty()) {
    j["other_sets"] = nlohmann::ordered_json::object();
    for (const auto& [k, v] : r.other_sets) j["other_sets"][k] = to_json(v);
  }
  if (!r.missing.empty()) j["missing"] = r.missing;
  j["units"] = {{"mpjre_deg", "degrees"},
                {"mpjpe_cm", "cm"},
                {"mpjve_cm", "cm"},
                {"jitter", "10^2 m/s^3"},
                {"truth_jitter", "10^2 m/s^3"}};
  return j.dump(2);
}

void write_results_json(const EvalResults& r, const std::string& path) {
  write_text_file(path, results_json(r) + "\n");
}

}  // namespace imuposer
