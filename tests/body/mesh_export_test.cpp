#include "imuposer/body/mesh_export.h"

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/skinning.h"
#include "imuposer/core/error.h"
#include "test_support.h"

namespace imuposer {
namespace {

TEST(MeshExport, WritesPlyObjAndGlbWithVertexColours) {
  const auto dir = test::scratch_dir();
  const BodyModel b = load_default_body();
  const Colours c = joint_colours(b);
  for (const char* name : {"m.ply", "m.obj", "m.glb"}) {
    const auto path = (dir / name).string();
    export_mesh(b.v_template, b.faces, c, path, mesh_format_for_path(path));
    Assimp::Importer imp;
    const aiScene* s = imp.ReadFile(path, 0);
    ASSERT_TRUE(s && s->mNumMeshes == 1) << name << ": " << imp.GetErrorString();
    const aiMesh* m = s->mMeshes[0];
    EXPECT_EQ(m->mNumFaces, static_cast<unsigned>(b.faces.rows())) << name;
    ASSERT_TRUE(m->HasVertexColors(0)) << name;
    // Vertex 0 of the file matches some source vertex with its colour (OBJ re-orders vertices).
    const aiVector3D p = m->mVertices[0];
    int match = -1;
    for (int v = 0; v < b.vertex_count(); ++v)
      if ((b.v_template.row(v) - Eigen::RowVector3d(p.x, p.y, p.z)).norm() < 1e-5) match = v;
    ASSERT_GE(match, 0) << name;
    EXPECT_NEAR(m->mColors[0][0].r, c(match, 0), 1.0 / 255 + 1e-6) << name;
    EXPECT_NEAR(m->mColors[0][0].g, c(match, 1), 1.0 / 255 + 1e-6) << name;
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "m.mtl"));
  // Only the outputs, no temporary folders.
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += 1 + 0 * e.is_regular_file();
  EXPECT_EQ(entries, 4);
}

TEST(MeshExport, RejectsUnknownFormatsAndMissingFolders) {
  const auto dir = test::scratch_dir();
  EXPECT_THROW(mesh_format_for_path((dir / "m.xyz").string()), InputError);
  const BodyModel b = load_default_body();
  EXPECT_THROW(export_mesh(b.v_template, b.faces, uniform_colours(b.vertex_count()), (dir / "no" / "m.ply").string(),
                           MeshFormat::ply),
               InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
}

}  // namespace
}  // namespace imuposer
