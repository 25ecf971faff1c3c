// The OBJ is parsed here rather than through assimp because the rig and weights address vertices by
// their index in the file, which assimp's OBJ importer does not preserve (it splits and re-indexes
// vertices per group and texture coordinate).
#include "imuposer/body/makehuman_import.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "imuposer/body/joint_regressor_fit.h"
#include "imuposer/body/rest_pose_alignment.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/json_file.h"
#include "imuposer/core/text_file.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
constexpr double kDecimetre = 0.1;

// SMPL joint ← the MakeHuman bone whose head is that joint.
const std::map<std::string, int> kBoneToSmpl = {
    {"root", 0},         {"upperleg01.L", 1},  {"upperleg01.R", 2},  {"spine03", 3},       {"lowerleg01.L", 4},
    {"lowerleg01.R", 5}, {"spine02", 6},       {"foot.L", 7},        {"foot.R", 8},        {"spine01", 9},
    {"toe3-1.L", 10},    {"toe3-1.R", 11},     {"neck01", 12},       {"clavicle.L", 13},   {"clavicle.R", 14},
    {"head", 15},        {"upperarm01.L", 16}, {"upperarm01.R", 17}, {"lowerarm01.L", 18}, {"lowerarm01.R", 19},
    {"wrist.L", 20},     {"wrist.R", 21},      {"finger3-1.L", 22},  {"finger3-1.R", 23}};

struct Obj {
  std::vector<Eigen::Vector3d> vertices;           // all vertices of the file, metres
  std::vector<std::array<int, 3>> body_triangles;  // file vertex indices (0-based), `body` group only
};

std::ifstream open_or_fail(const fs::path& p) {
  std::error_code ec;
  if (fs::exists(p, ec)) require_regular_file(p.string(), "MakeHuman data file");
  std::ifstream in(p);
  if (!in) throw InputError(p.string() + ": cannot open (is this a MakeHuman data folder?)");
  return in;
}

Obj read_obj(const fs::path& path) {
  std::ifstream in = open_or_fail(path);
  Obj obj;
  std::string line, group;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.size() < 2) continue;
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      Eigen::Vector3d v;
      if (!(ss >> v.x() >> v.y() >> v.z()))
        throw InputError(path.string() + ":" + std::to_string(lineno) + ": bad vertex line");
      obj.vertices.push_back(v * kDecimetre);
    } else if (tag == "g") {
      ss >> group;
    } else if (tag == "f" && group == "body") {
      std::vector<int> idx;
      std::string item;
      while (ss >> item) {
        const int i = std::atoi(item.c_str());
        if (i < 1 || i > static_cast<int>(obj.vertices.size()))
          throw InputError(path.string() + ":" + std::to_string(lineno) + ": face index " + item + " out of range");
        idx.push_back(i - 1);
      }
      for (std::size_t k = 2; k < idx.size(); ++k) obj.body_triangles.push_back({idx[0], idx[k - 1], idx[k]});
    }
  }
  if (obj.body_triangles.empty()) throw InputError(path.string() + ": no faces in group 'body'");
  return obj;
}

// SMPL joint of every bone: its own mapping, the finger/toe rules, else its nearest mapped ancestor.
std::map<std::string, int> fold_bones(const nlohmann::json& bones, const std::string& what) {
  std::map<std::string, int> out;
  for (auto& [name, bone] : bones.items()) {
    std::string b = name;
    const std::string side = name.size() > 2 ? name.substr(name.size() - 2) : "";
    for (int guard = 0; guard < 256; ++guard) {
      if (auto it = kBoneToSmpl.find(b); it != kBoneToSmpl.end()) {
        out[name] = it->second;
        break;
      }
      if (b.rfind("finger", 0) == 0 &&
          b.rfind("finger1", 0) != 0) {  // fingers 2–5 → hand; the thumb stays with the wrist
        out[name] = side == ".L" ? 22 : 23;
        break;
      }
      if (b.rfind("toe", 0) == 0) {
        out[name] = side == ".L" ? 10 : 11;
        break;
      }
      const auto& parent = bones[b]["parent"];
      if (parent.is_null()) throw InputError(what + ": bone '" + name + "' has no mapped ancestor");
      b = parent.get<std::string>();
      if (!bones.contains(b)) throw InputError(what + ": bone '" + name + "' has unknown parent '" + b + "'");
    }
  }
  return out;
}

std::vector<fs::path> target_files(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && lower_extension(e.path()) == ".target") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

BodyModel import_makehuman(const std::string& dir_text) {
  const fs::path dir(dir_text);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir_text + ": no such folder");
  const Obj obj = read_obj(dir / "base.obj");
  const fs::path skel_path = dir / "default.mhskel", weights_path = dir / "default_weights.mhw";
  const nlohmann::json skel = read_json_file(skel_path.string(), "MakeHuman skeleton");
  const nlohmann::json wfile = read_json_file(weights_path.string(), "MakeHuman weights");
  if (!skel.contains("bones") || !skel.contains("joints"))
    throw InputError(skel_path.string() + ": missing 'bones' or 'joints'");
  if (!wfile.contains("weights")) throw InputError(weights_path.string() + ": missing 'weights'");

  // Skin vertices: those the body faces use, in file order.
  const int nfile = static_cast<int>(obj.vertices.size());
  std::vector<int> to_body(nfile, -1);
  for (const auto& t : obj.body_triangles)
    for (int i : t) to_body[i] = 0;
  BodyModel b;
  std::vector<int> from_body;
  for (int i = 0; i < nfile; ++i)
    if (to_body[i] == 0) {
      to_body[i] = static_cast<int>(from_body.size());
      from_body.push_back(i);
    }
  const int V = static_cast<int>(from_body.size());
  b.v_template.resize(V, 3);
  for (int v = 0; v < V; ++v) b.v_template.row(v) = obj.vertices[from_body[v]].transpose();
  b.faces.resize(static_cast<Eigen::Index>(obj.body_triangles.size()), 3);
  for (std::size_t t = 0; t < obj.body_triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) b.faces(static_cast<Eigen::Index>(t), c) = to_body[obj.body_triangles[t][c]];
  b.name = "MakeHuman";
  b.licence = "CC0-1.0 (MakeHuman base mesh, default rig and weights)";
  b.parents.assign(kSmplParents.begin(), kSmplParents.end());
  b.joint_names.assign(kSmplJointNames.begin(), kSmplJointNames.end());

  // Joint positions: the vertex mean of the head of each mapped bone.
  Vertices joints(kSmplJointCount, 3);
  for (const auto& [bone, j] : kBoneToSmpl) {
    const std::string where = skel_path.string() + ":bones:" + bone;
    if (!skel["bones"].contains(bone)) throw InputError(where + ": bone missing from the rig");
    const std::string head = skel["bones"][bone]["head"].get<std::string>();
    if (!skel["joints"].contains(head)) throw InputError(skel_path.string() + ":joints:" + head + ": missing");
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const auto ids = skel["joints"][head].get<std::vector<int>>();
    for (int i : ids) {
      if (i < 0 || i >= nfile)
        throw InputError(skel_path.string() + ":joints:" + head + ": vertex " + std::to_string(i) + " out of range");
      sum += obj.vertices[i];
    }
    if (ids.empty()) throw InputError(skel_path.string() + ":joints:" + head + ": no vertices");
    joints.row(j) = (sum / static_cast<double>(ids.size())).transpose();
  }

  // Skinning weights folded onto the 24 joints, skin vertices only, normalized per vertex.
  const auto bone_joint = fold_bones(skel["bones"], skel_path.string());
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(V, kSmplJointCount);
  for (auto& [bone, list] : wfile["weights"].items()) {
    auto it = bone_joint.find(bone);
    if (it == bone_joint.end()) throw InputError(weights_path.string() + ":weights:" + bone + ": bone not in the rig");
    for (const auto& pair : list) {
      const int i = pair.at(0).get<int>();
      if (i < 0 || i >= nfile)
        throw InputError(weights_path.string() + ":weights:" + bone + ": vertex " + std::to_string(i) +
                         " out of range");
      if (to_body[i] >= 0) w(to_body[i], it->second) += pair.at(1).get<double>();
    }
  }
  std::vector<Eigen::Triplet<double>> trip;
  for (int v = 0; v < V; ++v) {
    const double s = w.row(v).sum();
    if (s <= 0)
      throw InputError(weights_path.string() + ": skin vertex " + std::to_string(from_body[v]) + " has no weights");
    for (int j = 0; j < kSmplJointCount; ++j)
      if (w(v, j) > 0) trip.emplace_back(v, j, w(v, j) / s);
  }
  b.skinning_weights.resize(V, kSmplJointCount);
  b.skinning_weights.setFromTriplets(trip.begin(), trip.end());
  b.joint_regressor = fit_joint_regressor(b.v_template, b.skinning_weights, b.parents, joints);

  // Shape targets as blend shapes (file vertex index, dx, dy, dz in decimetres).
  const auto targets = target_files(dir / "targets");
  b.shape_dirs = Eigen::MatrixXd::Zero(3 * V, static_cast<Eigen::Index>(targets.size()));
  for (std::size_t k = 0; k < targets.size(); ++k) {
    std::ifstream in = open_or_fail(targets[k]);
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ss(line);
      int i;
      Eigen::Vector3d d;
      if (!(ss >> i >> d.x() >> d.y() >> d.z()) || i < 0 || i >= nfile)
        throw InputError(targets[k].string() + ":" + std::to_string(lineno) + ": expected 'vertex dx dy dz'");
      if (to_body[i] >= 0) b.shape_dirs.block<3, 1>(3 * to_body[i], static_cast<Eigen::Index>(k)) = d * kDecimetre;
    }
    b.shape_names.push_back(fs::relative(targets[k], dir / "targets").replace_extension().string());
  }

  finish_imported_body(b, dir_text);
  return b;
}

}  // namespace imuposer
