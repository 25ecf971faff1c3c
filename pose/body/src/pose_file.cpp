#include "imuposer/body/pose_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"

namespace imuposer {
namespace {

Eigen::Vector3d read_vec3(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw InputError(what + ": expected an array of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) throw InputError(what + ": expected an array of 3 numbers");
    v[i] = j[i].get<double>();
    if (!std::isfinite(v[i])) throw InputError(what + ": value is not finite");
  }
  return v;
}

}  // namespace

Pose parse_pose_json(const std::string& text, const BodyModel& body, const std::string& what) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax errors, and numbers out of range (1e999)
    throw InputError(what + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object()) throw InputError(what + ": expected a JSON object with \"joints\" or \"pose\"");
  const int J = body.joint_count();
  Pose pose = identity_pose(J);
  if (j.contains("joints") && j.contains("pose"))
    throw InputError(what + ": give either \"joints\" or \"pose\", not both");
  if (j.contains("joints")) {
    if (!j["joints"].is_object()) throw InputError(what + ":joints: expected an object of joint name → axis-angle");
    for (auto& [name, value] : j["joints"].items()) {
      const int k = joint_index(body, name);
      if (k < 0)
        throw InputError(what + ":joints: unknown joint '" + name + "' (see `imuposer body info` for joint_names)");
      pose.rotations[k] = axis_angle_to_matrix(read_vec3(value, what + ":joints:" + name));
    }
  } else if (j.contains("pose")) {
    const nlohmann::json& p = j["pose"];
    if (!p.is_array()) throw InputError(what + ":pose: expected an array");
    const bool nested = !p.empty() && p[0].is_array();
    const std::size_t n = nested ? p.size() : p.size() / 3;
    if ((!nested && p.size() % 3 != 0) || n != static_cast<std::size_t>(J))
      throw InputError(what + ":pose: has " +
                       (nested ? std::to_string(p.size()) + " joints" : std::to_string(p.size()) + " numbers") +
                       " (expected " + std::to_string(J) + " joints × 3 axis-angle values)");
    for (int k = 0; k < J; ++k) {
      const std::string field = what + ":pose[" + std::to_string(k) + "]";
      Eigen::Vector3d aa = nested ? read_vec3(p[k], field)
                                  : read_vec3(nlohmann::json::array({p[3 * k], p[3 * k + 1], p[3 * k + 2]}), field);
      pose.rotations[k] = axis_angle_to_matrix(aa);
    }
  } else {
    throw InputError(what + ": expected a \"joints\" or \"pose\" field");
  }
  if (j.contains("translation")) pose.translation = read_vec3(j["translation"], what + ":translation");
  return pose;
}

Pose read_pose_file(const std::string& path, const BodyModel& body) {
  return parse_pose_json(read_text_file(path, "pose file"), body, path);
}

}  // namespace imuposer
