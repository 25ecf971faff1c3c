#include "imuposer/motion/retarget_map.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>

#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/option_error.h"
#include "token_lines.h"

namespace imuposer {

// Defined in the build-generated shipped_maps.cpp: (name, JSON text) of every assets/maps/*.json.
extern const std::vector<std::pair<std::string, std::string>>& shipped_retarget_map_texts();

RetargetMap parse_retarget_map(const std::string& json_text, const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || !j.contains("joints") || !j["joints"].is_object())
    throw InputError(where + ": expected an object with a \"joints\" object (SMPL joint name → source joint name)");
  RetargetMap map;
  if (j.contains("name") && !j["name"].is_string()) throw InputError(where + ":name: expected a string");
  map.name = j.contains("name") ? j["name"].get<std::string>() : std::filesystem::path(where).stem().string();
  std::map<std::string, std::string> used;
  for (const auto& [key, value] : j["joints"].items()) {
    const int s = smpl_joint_index(key);
    if (s < 0)
      throw InputError(where + ":joints." + key + ": not an SMPL joint name (pelvis, left_hip, …, right_hand)");
    if (value.is_null()) continue;
    if (!value.is_string() || value.get<std::string>().empty())
      throw InputError(where + ":joints." + key + ": expected a source joint name or null");
    const std::string name = value.get<std::string>();
    if (used.count(name))
      throw InputError(where + ":joints." + key + ": '" + name + "' is already mapped to " + used[name]);
    used[name] = key;
    map.joints[s] = name;
  }
  if (map.joints[0].empty()) throw InputError(where + ":joints.pelvis: the pelvis must be mapped");
  return map;
}

RetargetMap read_retarget_map(const std::string& path) {
  return parse_retarget_map(read_text_file(path, "joint map"), path);
}

std::vector<std::string> shipped_retarget_map_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : shipped_retarget_map_texts()) names.push_back(name);
  return names;
}

namespace {
std::string joined_names() {
  std::string s;
  for (const auto& n : shipped_retarget_map_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

RetargetMap shipped_retarget_map(const std::string& name) {
  for (const auto& [n, text] : shipped_retarget_map_texts())
    if (n == name) return parse_retarget_map(text, "assets/maps/" + n + ".json");
  throw OptionError("map", "\x1f " + name + ": no such shipped joint map (shipped: " + joined_names() +
                   "; or give a JSON file)");
}

RetargetMap choose_retarget_map(const SkeletonClip& clip, const std::string& spec) {
  if (!spec.empty()) {
    if (std::filesystem::exists(spec) || spec.find('/') != std::string::npos || lower_extension(spec) == ".json")
      return read_retarget_map(spec);
    return shipped_retarget_map(spec);
  }
  for (const auto& name : shipped_retarget_map_names()) {
    const RetargetMap map = shipped_retarget_map(name);
    bool all = true;
    for (const auto& j : map.joints)
      if (!j.empty() && clip.joint_index(j) < 0) {
        all = false;
        break;
      }
    if (all) return map;
  }
  throw OptionError("map", clip.source + ": no shipped joint map fits this skeleton (root '" +
                   (clip.joints.empty() ? std::string() : clip.joints[0].name) + "'; shipped: " + joined_names() +
                   "); write one (docs/motion-import.md) and name it (\x1f FILE)");
}

void validate_retarget_map(const RetargetMap& map, const SkeletonClip& clip) {
  std::array<int, kSmplJointCount> src{};
  for (int s = 0; s < kSmplJointCount; ++s) {
    src[s] = map.joints[s].empty() ? -1 : clip.joint_index(map.joints[s]);
    if (!map.joints[s].empty() && src[s] < 0)
      throw InputError(clip.source + ": joint map '" + map.name + "' names '" + map.joints[s] + "' for SMPL " +
                       std::string(kSmplJointNames[s]) + ", which this skeleton does not have");
  }
  for (int s = 1; s < kSmplJointCount; ++s) {
    if (src[s] < 0) continue;
    int p = kSmplParents[s];
    while (p >= 0 && src[p] < 0) p = kSmplParents[p];  // nearest mapped SMPL ancestor
    if (p < 0) continue;
    int a = clip.joints[src[s]].parent;
    while (a >= 0 && a != src[p]) a = clip.joints[a].parent;
    if (a != src[p])
      throw InputError(clip.source + ": joint map '" + map.name + "': '" + map.joints[s] + "' (SMPL " +
                       std::string(kSmplJointNames[s]) + ") does not descend from '" + map.joints[p] + "' (SMPL " +
                       std::string(kSmplJointNames[p]) + ")");
  }
}

}  // namespace imuposer
