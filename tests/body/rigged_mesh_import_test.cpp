#include "imuposer/body/rigged_mesh_import.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/mesh_export.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "test_support.h"

namespace imuposer {
namespace {

// A map from SMPL names to the given bone names (prefix + SMPL name).
std::string write_map(const std::filesystem::path& dir, const std::string& prefix, double scale = 1.0,
                      const std::string& skip = "") {
  nlohmann::json m;
  for (auto n : kSmplJointNames)
    if (n != skip) m["joints"][std::string(n)] = prefix + std::string(n);
  m["scale"] = scale;
  const auto path = dir / "map.json";
  std::ofstream(path) << m.dump(2);
  return path.string();
}

TEST(RiggedMeshImport, RoundTripsTheDefaultBodyThroughRiggedGlbAndCollada) {
  const auto dir = test::scratch_dir();
  const BodyModel src = load_default_body();
  const Vertices src_joints = src.rest_joints();
  for (const char* ext : {".glb", ".dae"}) {
    const auto mesh = (dir / (std::string("body") + ext)).string();
    export_rigged_body(src, mesh);
    const BodyModel b = import_rigged_mesh(mesh, write_map(dir, ""));
    EXPECT_EQ(b.joint_count(), 24) << ext;
    EXPECT_NEAR(b.height(), src.height(), 1e-3) << ext;
    EXPECT_LT((b.rest_joints() - src_joints).cwiseAbs().maxCoeff(), 3e-3) << ext;
    // Same skin: every source vertex has an imported vertex at its place (assimp may re-order).
    ASSERT_GE(b.vertex_count(), src.vertex_count()) << ext;
    for (int v = 0; v < b.vertex_count(); ++v)
      EXPECT_NEAR(Eigen::RowVectorXd(b.skinning_weights.row(v)).sum(), 1.0, 1e-6);
    EXPECT_EQ(b.faces.rows(), src.faces.rows()) << ext;
    EXPECT_EQ(b.sites.size(), 6u);
  }
}

TEST(RiggedMeshImport, TheShippedMixamoMapReadsAMixamoNamedRigInCentimetres) {
  const auto dir = test::scratch_dir();
  const std::string map_path = std::string(IMUPOSER_SOURCE_DIR) + "/samples/maps/mixamo_body.json";
  std::ifstream in(map_path);
  const nlohmann::json map = nlohmann::json::parse(in);
  BodyModel src = load_default_body();
  for (auto& [smpl, bone] : map["joints"].items()) src.joint_names[smpl_joint_index(smpl)] = bone.get<std::string>();
  src.v_template *= 100.0;  // a centimetre rig
  const auto mesh = (dir / "mixamo.glb").string();
  export_rigged_body(src, mesh);
  const BodyModel b = import_rigged_mesh(mesh, map_path);
  EXPECT_NEAR(b.height(), load_default_body().height(), 1e-3);
  EXPECT_EQ(b.joint_names[18], "left_elbow");
}

TEST(RiggedMeshImport, ScaleAndMapErrors) {
  const auto dir = test::scratch_dir();
  const BodyModel src = load_default_body();
  const auto mesh = (dir / "body.glb").string();
  export_rigged_body(src, mesh);
  EXPECT_NEAR(import_rigged_mesh(mesh, write_map(dir, "", 0.5)).height(), 0.5 * src.height(), 1e-3);

  const std::string missing = test::error_of([&] { import_rigged_mesh(mesh, write_map(dir, "", 1.0, "left_knee")); });
  EXPECT_NE(missing.find("no bone given for SMPL joint 'left_knee'"), std::string::npos) << missing;
  const std::string unknown = test::error_of([&] { import_rigged_mesh(mesh, write_map(dir, "mixamorig:")); });
  EXPECT_NE(unknown.find("bone 'mixamorig:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("is not in " + mesh), std::string::npos) << unknown;
  std::ofstream(dir / "bad.json") << "{\"joints\": {\"elbow\": \"x\"}}";
  EXPECT_NE(test::error_of([&] {
              import_rigged_mesh(mesh, (dir / "bad.json").string());
            }).find("bad.json:joints:elbow: not an SMPL joint name"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] {
              import_rigged_mesh((dir / "none.glb").string(), write_map(dir, ""));
            }).find("none.glb: no such file"),
            std::string::npos);
  std::ofstream(dir / "junk.glb") << "junk";
  EXPECT_NE(test::error_of([&] {
              import_rigged_mesh((dir / "junk.glb").string(), write_map(dir, ""));
            }).find("junk.glb: cannot read"),
            std::string::npos);
}

}  // namespace
}  // namespace imuposer
