#include "imuposer/body/rigged_mesh_import.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>

#include "imuposer/body/joint_regressor_fit.h"
#include "imuposer/body/rest_pose_alignment.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/json_file.h"

namespace imuposer {
namespace {

struct JointMap {
  std::map<std::string, int> bone_to_joint;  // source bone name → SMPL joint
  double scale = 1.0;
  bool z_up = false;
};

JointMap read_joint_map(const std::string& path) {
  const nlohmann::json j = read_json_file(path, "joint map");
  if (!j.is_object() || !j.contains("joints") || !j["joints"].is_object())
    throw InputError(path + ": expected {\"joints\": {SMPL joint name: source bone name, ...}}");
  JointMap m;
  for (auto& [smpl, bone] : j["joints"].items()) {
    const int k = smpl_joint_index(smpl);
    if (k < 0) throw InputError(path + ":joints:" + smpl + ": not an SMPL joint name");
    if (!bone.is_string()) throw InputError(path + ":joints:" + smpl + ": expected a bone name");
    m.bone_to_joint[bone.get<std::string>()] = k;
  }
  for (int k = 0; k < kSmplJointCount; ++k) {
    bool found = false;
    for (const auto& [b, jj] : m.bone_to_joint) found |= jj == k;
    if (!found)
      throw InputError(path + ":joints: no bone given for SMPL joint '" + std::string(kSmplJointNames[k]) + "'");
  }
  if (j.contains("scale")) {
    if (!j["scale"].is_number() || !(j["scale"].get<double>() > 0))
      throw InputError(path + ":scale: expected a positive number");
    m.scale = j["scale"].get<double>();
  }
  if (j.contains("up")) {
    const std::string up = j["up"].is_string() ? j["up"].get<std::string>() : "";
    if (up != "y" && up != "z") throw InputError(path + ":up: expected \"y\" or \"z\"");
    m.z_up = up == "z";
  }
  return m;
}

aiMatrix4x4 global_transform(const aiNode* n) {
  aiMatrix4x4 m = n->mTransformation;
  for (const aiNode* p = n->mParent; p; p = p->mParent) m = p->mTransformation * m;
  return m;
}

void collect_nodes(const aiNode* n, std::map<std::string, const aiNode*>& out) {
  out[n->mName.C_Str()] = n;
  for (unsigned i = 0; i < n->mNumChildren; ++i) collect_nodes(n->mChildren[i], out);
}

void find_mesh_nodes(const aiNode* n, std::map<unsigned, const aiNode*>& out) {
  for (unsigned i = 0; i < n->mNumMeshes; ++i) out.emplace(n->mMeshes[i], n);
  for (unsigned i = 0; i < n->mNumChildren; ++i) find_mesh_nodes(n->mChildren[i], out);
}

// SMPL joint of a node: its own mapping or that of its nearest mapped ancestor; −1 if none.
int folded_joint(const aiNode* n, const JointMap& m) {
  for (; n; n = n->mParent)
    if (auto it = m.bone_to_joint.find(n->mName.C_Str()); it != m.bone_to_joint.end()) return it->second;
  return -1;
}

}  // namespace

BodyModel import_rigged_mesh(const std::string& mesh_path, const std::string& map_path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(mesh_path, ec)) throw InputError(mesh_path + ": no such file");
  const JointMap map = read_joint_map(map_path);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(mesh_path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode)
    throw InputError(mesh_path + ": cannot read (" + std::string(importer.GetErrorString()) + ")");
  std::map<std::string, const aiNode*> nodes;
  collect_nodes(scene->mRootNode, nodes);
  for (const auto& [bone, j] : map.bone_to_joint)
    if (!nodes.count(bone))
      throw InputError(map_path + ":joints:" + std::string(kSmplJointNames[j]) + ": bone '" + bone + "' is not in " +
                       mesh_path);
  std::map<unsigned, const aiNode*> mesh_nodes;
  find_mesh_nodes(scene->mRootNode, mesh_nodes);

  // Axis and unit conversion into SMPL's frame (metres, Y up).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  if (map.z_up) axes << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  auto convert = [&](const aiVector3D& p) {
    return Eigen::Vector3d(map.scale * (axes * Eigen::Vector3d(p.x, p.y, p.z)));
  };

  std::vector<Eigen::Vector3d> verts;
  std::vector<std::array<int, 3>> tris;
  std::vector<std::map<int, double>> weights;
  Vertices joints = Vertices::Zero(kSmplJointCount, 3);
  std::vector<bool> joint_set(kSmplJointCount, false);
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[mi];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const aiNode* node = mesh_nodes.count(mi) ? mesh_nodes[mi] : scene->mRootNode;
    // Skinned meshes are in their bind pose in mesh space; the node places them in the scene.
    const aiMatrix4x4 to_scene = global_transform(node);
    const int base = static_cast<int>(verts.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) verts.push_back(convert(to_scene * mesh->mVertices[v]));
    weights.resize(verts.size());
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      if (mesh->mFaces[f].mNumIndices == 3)
        tris.push_back({base + static_cast<int>(mesh->mFaces[f].mIndices[0]),
                        base + static_cast<int>(mesh->mFaces[f].mIndices[1]),
                        base + static_cast<int>(mesh->mFaces[f].mIndices[2])});
    for (unsigned bi = 0; bi < mesh->mNumBones; ++bi) {
      const aiBone* bone = mesh->mBones[bi];
      auto nit = nodes.find(bone->mName.C_Str());
      const int j = nit == nodes.end() ? -1 : folded_joint(nit->second, map);
      if (j < 0) continue;  // a bone outside every mapped chain: its vertices fall back to the pelvis
      if (auto own = map.bone_to_joint.find(bone->mName.C_Str());
          own != map.bone_to_joint.end() && !joint_set[own->second]) {
        aiMatrix4x4 bind = bone->mOffsetMatrix;
        bind.Inverse();
        joints.row(own->second) = convert(to_scene * (bind * aiVector3D(0, 0, 0))).transpose();
        joint_set[own->second] = true;
      }
      for (unsigned k = 0; k < bone->mNumWeights; ++k) {
        const aiVertexWeight& w = bone->mWeights[k];
        if (w.mVertexId < mesh->mNumVertices && w.mWeight > 0) weights[base + w.mVertexId][j] += w.mWeight;
      }
    }
  }
  if (tris.empty()) throw InputError(mesh_path + ": holds no triangle mesh");
  for (const auto& [bone, j] : map.bone_to_joint)
    if (!joint_set[j]) {  // a mapped bone without skin: take its node's scene transform
      joints.row(j) = convert(global_transform(nodes[bone]) * aiVector3D(0, 0, 0)).transpose();
      joint_set[j] = true;
    }

  BodyModel b;
  b.name = std::filesystem::path(mesh_path).stem().string();
  b.licence = "see the licence of " + std::filesystem::path(mesh_path).filename().string();
  b.v_template.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (std::size_t v = 0; v < verts.size(); ++v) b.v_template.row(static_cast<Eigen::Index>(v)) = verts[v].transpose();
  b.faces.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int c = 0; c < 3; ++c) b.faces(static_cast<Eigen::Index>(t), c) = tris[t][c];
  std::vector<Eigen::Triplet<double>> trip;
  for (std::size_t v = 0; v < weights.size(); ++v) {
    double s = 0;
    for (const auto& [j, w] : weights[v]) s += w;
    if (s <= 0)
      trip.emplace_back(static_cast<int>(v), 0, 1.0);
    else
      for (const auto& [j, w] : weights[v]) trip.emplace_back(static_cast<int>(v), j, w / s);
  }
  b.skinning_weights.resize(b.v_template.rows(), kSmplJointCount);
  b.skinning_weights.setFromTriplets(trip.begin(), trip.end());
  b.parents.assign(kSmplParents.begin(), kSmplParents.end());
  b.joint_names.assign(kSmplJointNames.begin(), kSmplJointNames.end());
  b.joint_regressor = fit_joint_regressor(b.v_template, b.skinning_weights, b.parents, joints);
  finish_imported_body(b, mesh_path);
  return b;
}

}  // namespace imuposer
