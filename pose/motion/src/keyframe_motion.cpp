#include "imuposer/motion/keyframe_motion.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "imuposer/body/pose_file.h"
#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

namespace {

// One keyframe as a vector: 3 axis-angle values per joint, then the translation.
struct Key {
  double t = 0;
  Eigen::VectorXd v;
};

}  // namespace

Motion parse_keyframe_motion(const std::string& text, const BodyModel& body, const std::string& what) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || !j.contains("keyframes") || !j["keyframes"].is_array())
    throw InputError(what + ": expected an object with \"keyframes\": [...]");
  const double fps = j.value("fps", 60.0);
  const int repeat = j.value("repeat", 1);
  check_frame_rate(fps, what + ":fps");
  if (repeat < 1) throw InputError(what + ":repeat: must be at least 1");
  Eigen::Vector3d advance = Eigen::Vector3d::Zero();
  if (j.contains("advance")) {
    if (!j["advance"].is_array() || j["advance"].size() != 3) throw InputError(what + ":advance: expected [x, y, z]");
    for (int k = 0; k < 3; ++k) advance[k] = j["advance"][k].get<double>();
  }
  const int J = body.joint_count();
  std::vector<Key> keys;
  for (std::size_t i = 0; i < j["keyframes"].size(); ++i) {
    const nlohmann::json& kf = j["keyframes"][i];
    const std::string where = what + ":keyframes[" + std::to_string(i) + "]";
    if (!kf.is_object() || !kf.contains("t") || !kf["t"].is_number()) throw InputError(where + ": needs a time \"t\"");
    nlohmann::json pose_part = kf;
    pose_part.erase("t");
    if (!pose_part.contains("joints") && !pose_part.contains("pose"))
      pose_part["joints"] = nlohmann::json::object();  // the rest pose
    const Pose p = parse_pose_json(pose_part.dump(), body, where);
    Key k;
    k.t = kf["t"].get<double>();
    k.v.resize(3 * J + 3);
    for (int jj = 0; jj < J; ++jj) k.v.segment<3>(3 * jj) = matrix_to_axis_angle(p.rotations[jj]);
    k.v.tail<3>() = p.translation;
    if (i == 0 ? k.t != 0 : !(k.t > keys.back().t)) throw InputError(where + ":t: times start at 0 and increase");
    keys.push_back(std::move(k));
  }
  if (keys.size() < 2) throw InputError(what + ": needs at least two keyframes");
  // Unroll the cycles: cycle c's keys (the first one after cycle 0 skipped: it is the previous last).
  const double period = keys.back().t;
  std::vector<Key> all;
  for (int c = 0; c < repeat; ++c)
    for (std::size_t i = c == 0 ? 0 : 1; i < keys.size(); ++i) {
      Key k = keys[i];
      k.t += c * period;
      k.v.tail<3>() += c * advance;
      all.push_back(std::move(k));
    }
  const bool loops = repeat > 1;
  const auto tangent = [&](std::size_t i) -> Eigen::VectorXd {
    const std::size_t n = all.size();
    if (i > 0 && i + 1 < n) return (all[i + 1].v - all[i - 1].v) / (all[i + 1].t - all[i - 1].t);
    if (!loops) return Eigen::VectorXd::Zero(all[i].v.size());
    // A looping end: the tangent through the neighbours across the cycle boundary.
    const Key& prev = i == 0 ? keys[keys.size() - 2] : all[n - 2];
    const Key& next = i == 0 ? all[1] : keys[1];
    const double dt = i == 0 ? (period - prev.t) + next.t : (all[n - 1].t - prev.t) + next.t;
    Eigen::VectorXd pv = prev.v, nv = next.v;
    if (i == 0)
      pv.tail<3>() -= advance;
    else
      nv.tail<3>() += static_cast<double>(repeat) * advance;
    return (nv - pv) / dt;
  };
  Motion m;
  m.fps = fps;
  const int frames = static_cast<int>(std::floor(all.back().t * fps + 1e-9)) + 1;
  std::size_t seg = 0;
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    while (seg + 2 < all.size() && t > all[seg + 1].t) ++seg;
    const Key &a = all[seg], &b = all[seg + 1];
    const double h = b.t - a.t, u = std::clamp((t - a.t) / h, 0.0, 1.0);
    const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u, h01 = -2 * u * u * u + 3 * u * u,
                 h11 = u * u * u - u * u;
    const Eigen::VectorXd v = h00 * a.v + h10 * h * tangent(seg) + h01 * b.v + h11 * h * tangent(seg + 1);
    Pose p;
    p.rotations.resize(J);
    for (int jj = 0; jj < J; ++jj) p.rotations[jj] = axis_angle_to_matrix(v.segment<3>(3 * jj));
    p.translation = v.tail<3>();
    m.frames.push_back(std::move(p));
  }
  return m;
}

Motion read_keyframe_motion(const std::string& path, const BodyModel& body) {
  return parse_keyframe_motion(read_text_file(path, "keyframed motion"), body, path);
}

}  // namespace imuposer
