#include "imuposer/body/mesh_export.h"

#include <assimp/Exporter.hpp>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>

#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/text_file.h"

namespace imuposer {
namespace {

const char* assimp_format_id(MeshFormat f) {
  switch (f) {
    case MeshFormat::ply:
      return "ply";  // ASCII: assimp 5.2's binary PLY writes float colours under a uchar header
    case MeshFormat::obj:
      return "obj";
    case MeshFormat::glb:
      return "glb2";
  }
  return "";
}

// One mesh, one material, one node: the smallest scene assimp's exporters accept. The scene owns
// (and its destructor frees) everything allocated here.
std::unique_ptr<aiScene> make_scene(const Vertices& V, const Faces& F, const Colours& C) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("body");
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { new aiMaterial() };
  aiString name("skin");
  scene->mMaterials[0]->AddProperty(&name, AI_MATKEY_NAME);
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh* [1] { new aiMesh() };
  aiMesh* m = scene->mMeshes[0];
  m->mName = "body";
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(V.rows());
  m->mVertices = new aiVector3D[m->mNumVertices];
  m->mColors[0] = new aiColor4D[m->mNumVertices];
  for (unsigned i = 0; i < m->mNumVertices; ++i) {
    m->mVertices[i] = aiVector3D(static_cast<float>(V(i, 0)), static_cast<float>(V(i, 1)), static_cast<float>(V(i, 2)));
    m->mColors[0][i] = aiColor4D(C(i, 0), C(i, 1), C(i, 2), C(i, 3));
  }
  m->mNumFaces = static_cast<unsigned>(F.rows());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned t = 0; t < m->mNumFaces; ++t) {
    m->mFaces[t].mNumIndices = 3;
    m->mFaces[t].mIndices =
        new unsigned[3]{static_cast<unsigned>(F(t, 0)), static_cast<unsigned>(F(t, 1)), static_cast<unsigned>(F(t, 2))};
  }
  return scene;
}

// Adds the body's skeleton under the root node and its skinning weights as mesh bones. The bind pose
// is the rest pose: joint nodes carry pure translations, so each inverse bind matrix is a translation.
void add_skeleton(aiScene& scene, const BodyModel& body) {
  const Vertices J = body.rest_joints();
  const int nj = body.joint_count();
  std::vector<aiNode*> nodes(nj);
  std::vector<std::vector<aiNode*>> children(nj);
  for (int j = 0; j < nj; ++j) {
    nodes[j] = new aiNode(body.joint_names[j]);
    const Eigen::Vector3d t =
        body.parents[j] < 0 ? Eigen::Vector3d(J.row(j)) : Eigen::Vector3d(J.row(j) - J.row(body.parents[j]));
    aiMatrix4x4::Translation(
        aiVector3D(static_cast<float>(t.x()), static_cast<float>(t.y()), static_cast<float>(t.z())),
        nodes[j]->mTransformation);
    if (body.parents[j] >= 0) children[body.parents[j]].push_back(nodes[j]);
  }
  for (int j = 0; j < nj; ++j)
    if (!children[j].empty()) nodes[j]->addChildren(static_cast<unsigned>(children[j].size()), children[j].data());
  scene.mRootNode->addChildren(1, &nodes[0]);

  aiMesh* m = scene.mMeshes[0];
  std::vector<std::vector<aiVertexWeight>> per_joint(nj);
  for (int v = 0; v < body.vertex_count(); ++v)
    for (SparseRows::InnerIterator it(body.skinning_weights, v); it; ++it)
      per_joint[it.col()].emplace_back(static_cast<unsigned>(v), static_cast<float>(it.value()));
  m->mNumBones = static_cast<unsigned>(nj);
  m->mBones = new aiBone*[nj];
  for (int j = 0; j < nj; ++j) {
    aiBone* b = new aiBone();
    b->mName = body.joint_names[j];
    aiMatrix4x4::Translation(
        aiVector3D(static_cast<float>(-J(j, 0)), static_cast<float>(-J(j, 1)), static_cast<float>(-J(j, 2))),
        b->mOffsetMatrix);
    b->mNumWeights = static_cast<unsigned>(per_joint[j].size());
    b->mWeights = new aiVertexWeight[std::max<std::size_t>(1, per_joint[j].size())];
    std::copy(per_joint[j].begin(), per_joint[j].end(), b->mWeights);
    m->mBones[j] = b;
  }
}

// The files an exporter writes, kept in memory: assimp's own file writer ignores failed writes (a full
// disk gave an empty file and success), so each file is written afterwards through write_text_file,
// which checks every write and renames a complete temporary into place.
class MemoryStream : public Assimp::IOStream {
 public:
  explicit MemoryStream(std::string& bytes) : bytes_(bytes) {}
  size_t Read(void*, size_t, size_t) override { return 0; }
  size_t Write(const void* data, size_t size, size_t count) override {
    const size_t n = size * count;
    if (pos_ + n > bytes_.size()) bytes_.resize(pos_ + n);
    std::memcpy(bytes_.data() + pos_, data, n);
    pos_ += n;
    return count;
  }
  // Past the end is allowed, as in a file (the GLB writer skips its header, writes the chunks, then
  // comes back to write the header); the gap reads as zeros.
  aiReturn Seek(size_t offset, aiOrigin origin) override {
    const size_t base = origin == aiOrigin_SET ? 0 : origin == aiOrigin_CUR ? pos_ : bytes_.size();
    pos_ = base + offset;
    if (pos_ > bytes_.size()) bytes_.resize(pos_, '\0');
    return aiReturn_SUCCESS;
  }
  size_t Tell() const override { return pos_; }
  size_t FileSize() const override { return bytes_.size(); }
  void Flush() override {}

 private:
  std::string& bytes_;
  size_t pos_ = 0;
};

class MemoryFiles : public Assimp::IOSystem {
 public:
  bool Exists(const char* name) const override { return files.count(name) > 0; }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* name, const char* mode) override {
    if (std::strchr(mode, 'r')) return nullptr;  // exporters only write
    std::string& bytes = files[name];
    bytes.clear();
    return new MemoryStream(bytes);
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

  std::map<std::string, std::string> files;  // path as the exporter named it → bytes
};

// Runs assimp's exporter into memory, then writes each file it made (OBJ: the .obj and its .mtl) with
// write_text_file (atomic: a reader sees the old file or the whole new one).
void export_scene_atomically(const aiScene& scene, const char* format_id, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(output_target(path));  // through a symlink: the file it names
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) throw InputError(path + ": folder does not exist");
  Assimp::Exporter exporter;
  auto* files = new MemoryFiles;  // owned by the exporter from here
  exporter.SetIOHandler(files);
  if (exporter.Export(&scene, format_id, target.string()) != AI_SUCCESS)
    throw InputError(path + ": export failed (" + exporter.GetErrorString() + ")");
  for (const auto& [name, bytes] : files->files) write_text_file(name, bytes);
}

}  // namespace

MeshFormat mesh_format_for_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".glb") return MeshFormat::glb;
  throw InputError(path + ": unsupported mesh format '" + ext + "' (expected .ply, .obj or .glb)");
}

Colours uniform_colours(int n) {
  Colours c(n, 4);
  c.rowwise() = Eigen::RowVector4f(0.80f, 0.74f, 0.66f, 1.0f);  // light wood, like an artist's mannequin
  return c;
}

Colours joint_colours(const BodyModel& body) {
  static const float kPalette[12][3] = {{0.90f, 0.10f, 0.11f}, {0.22f, 0.49f, 0.72f}, {0.30f, 0.69f, 0.29f},
                                        {0.60f, 0.31f, 0.64f}, {1.00f, 0.50f, 0.00f}, {1.00f, 1.00f, 0.20f},
                                        {0.65f, 0.34f, 0.16f}, {0.97f, 0.51f, 0.75f}, {0.40f, 0.76f, 0.65f},
                                        {0.55f, 0.63f, 0.80f}, {0.65f, 0.85f, 0.33f}, {0.90f, 0.77f, 0.58f}};
  Colours c(body.vertex_count(), 4);
  for (int v = 0; v < body.vertex_count(); ++v) {
    int best = 0;
    double bw = -1;
    for (SparseRows::InnerIterator it(body.skinning_weights, v); it; ++it)
      if (it.value() > bw) {
        bw = it.value();
        best = static_cast<int>(it.col());
      }
    const float* p = kPalette[(best * 5) % 12];  // stride 5: neighbouring joints get distinct colours
    c.row(v) << p[0], p[1], p[2], 1.0f;
  }
  return c;
}

void export_mesh(const Vertices& V, const Faces& F, const Colours& colours, const std::string& path,
                 MeshFormat format) {
  if (colours.rows() != V.rows()) throw InputError(path + ": colour count does not match the vertex count");
  const auto scene = make_scene(V, F, colours);
  export_scene_atomically(*scene, assimp_format_id(format), path);
}

void export_rigged_body(const BodyModel& body, const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".glb" && ext != ".dae") throw InputError(path + ": a rigged body is written as .glb or .dae");
  const auto scene = make_scene(body.v_template, body.faces, uniform_colours(body.vertex_count()));
  add_skeleton(*scene, body);
  export_scene_atomically(*scene, ext == ".glb" ? "glb2" : "collada", path);
}

}  // namespace imuposer
