#include "imuposer/body/body_model_io.h"

#include <gtest/gtest.h>
#include <zip.h>

#include <cmath>
#include <random>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "test_support.h"

namespace imuposer {
namespace {

// An archive in the official SMPL/SMPL-H .npz layout (no imuposer_meta), with random contents.
// J = 24 (SMPL) or 52 (SMPL-H); dtypes as the official files use them.
NpzArchive smpl_layout(int J, int V = 60, int betas = 10, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  NpzArchive a;
  std::vector<double> vt(3 * V);
  for (auto& x : vt) x = u(rng);
  a["v_template"] = NpyArray::from_doubles(vt, {V, 3});
  std::vector<std::uint32_t> f;
  for (int t = 0; t + 2 < V; ++t) f.insert(f.end(), {std::uint32_t(t), std::uint32_t(t + 1), std::uint32_t(t + 2)});
  a["f"] = NpyArray::from_uint32(f, {static_cast<std::int64_t>(f.size() / 3), 3});
  std::vector<double> jr(J * V, 0.0), w(V * J, 0.0);
  for (int j = 0; j < J; ++j) {
    jr[j * V + (j % V)] = 0.25;
    jr[j * V + ((j + 1) % V)] = 0.75;
  }
  for (int v = 0; v < V; ++v) {
    w[v * J + (v % J)] = 0.6;
    w[v * J + ((v + 3) % J)] = 0.4;
  }
  a["J_regressor"] = NpyArray::from_doubles(jr, {J, V});
  a["weights"] = NpyArray::from_doubles(w, {V, J});
  std::vector<std::int64_t> kt(2 * J);
  for (int j = 0; j < J; ++j) {
    // SMPL's tree for the first 22 joints; SMPL-H hand chains hang off the wrists (20, 21).
    kt[j] = j == 0                ? 4294967295LL
            : (j < 24 && J == 24) ? kSmplParents[j]
                                  : (j < 22 ? kSmplParents[j] : (j < 37 ? 20 : 21));
    kt[J + j] = j;
  }
  a["kintree_table"] = NpyArray::from_int64(kt, {2, J});
  std::vector<double> sd(V * 3 * betas), pd(V * 3 * 9 * (J - 1));
  for (auto& x : sd) x = 0.01 * u(rng);
  for (auto& x : pd) x = 0.001 * u(rng);
  a["shapedirs"] = NpyArray::from_doubles(sd, {V, 3, betas});
  a["posedirs"] = NpyArray::from_doubles(pd, {V, 3, 9 * (J - 1)});
  return a;
}

std::string error_of(const NpzArchive& a) {
  try {
    body_model_from_npz(a, "model.npz");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BodyModelIo, ReadsTheSmplLayoutWrittenByTheProjectsWriter) {
  const auto dir = test::scratch_dir();
  const auto path = (dir / "SMPL_NEUTRAL.npz").string();
  const NpzArchive src = smpl_layout(24, 6890, 10);
  write_npz(path, src);
  const BodyModel b = load_body_model(path);
  EXPECT_EQ(b.vertex_count(), 6890);
  EXPECT_EQ(b.joint_count(), 24);
  EXPECT_EQ(b.shape_count(), 10);
  EXPECT_TRUE(b.has_pose_dirs());
  EXPECT_EQ(b.parents, std::vector<int>(kSmplParents.begin(), kSmplParents.end()));
  EXPECT_EQ(b.joint_names[18], "left_elbow");
  EXPECT_EQ(b.sites.at("lw"), 1961);  // the paper's sites on the official mesh
  EXPECT_EQ(b.sites.at("h"), 411);
  const auto vt = src.at("v_template").to_doubles();
  EXPECT_EQ(b.v_template(17, 2), vt[17 * 3 + 2]);
  // shapedirs (V,3,B) → row 3v+c.
  EXPECT_EQ(b.shape_dirs(3 * 5 + 1, 7), src.at("shapedirs").to_doubles()[(5 * 3 + 1) * 10 + 7]);
  EXPECT_DOUBLE_EQ(b.joint_regressor.coeff(3, 4), 0.75);
}

TEST(BodyModelIo, WriterAndReaderRoundTripEveryField) {
  const auto dir = test::scratch_dir();
  BodyModel a = body_model_from_npz(smpl_layout(24), "src");
  a.name = "round-trip";
  a.shape_names.assign(10, "");
  for (int k = 0; k < 10; ++k) a.shape_names[k] = "beta" + std::to_string(k);
  a.sites = {{"lw", 3}, {"h", 9}};
  save_body_model(a, (dir / "b.npz").string());
  const BodyModel b = load_body_model((dir / "b.npz").string());
  EXPECT_EQ(b.name, "round-trip");
  EXPECT_EQ(b.v_template, a.v_template);
  EXPECT_EQ(b.faces, a.faces);
  EXPECT_EQ(b.parents, a.parents);
  EXPECT_EQ(b.joint_names, a.joint_names);
  EXPECT_EQ(b.shape_names, a.shape_names);
  EXPECT_EQ(b.sites, a.sites);
  EXPECT_EQ(Eigen::MatrixXd(b.joint_regressor), Eigen::MatrixXd(a.joint_regressor));
  EXPECT_EQ(Eigen::MatrixXd(b.skinning_weights), Eigen::MatrixXd(a.skinning_weights));
  EXPECT_EQ(b.shape_dirs, a.shape_dirs);
  EXPECT_EQ(b.pose_dirs, a.pose_dirs);
}

TEST(BodyModelIo, ReducesSmplhToSmplsTwentyFourJoints) {
  const NpzArchive src = smpl_layout(52, 80, 16);
  const BodyModel b = body_model_from_npz(src, "smplh.npz");
  EXPECT_EQ(b.name, "SMPL-H");
  ASSERT_EQ(b.joint_count(), 24);
  EXPECT_EQ(b.pose_dirs.cols(), 9 * 23);
  const auto jr = src.at("J_regressor").to_doubles();
  // Slot 23 is SMPL-H joint 37 (right index finger base).
  for (int v = 0; v < 80; ++v) EXPECT_EQ(b.joint_regressor.coeff(23, v), jr[37 * 80 + v]);
  // Finger weights fold into the hand slots; every row still sums to 1.
  const auto w = src.at("weights").to_doubles();
  for (int v = 0; v < 80; ++v) {
    double left = 0;
    for (int j = 22; j < 37; ++j) left += w[v * 52 + j];
    EXPECT_NEAR(b.skinning_weights.coeff(v, 22), left, 1e-12);
    EXPECT_NEAR(Eigen::RowVectorXd(b.skinning_weights.row(v)).sum(), 1.0, 1e-12);
  }
  const auto pd = src.at("posedirs").to_doubles();
  // Pose blend shape of slot 22 (columns 189..197) comes from SMPL-H joint 22 (columns 189..197).
  EXPECT_EQ(b.pose_dirs(4, 9 * 21 + 2), pd[4 * 459 + 9 * 21 + 2]);
  // ... and slot 23 from joint 37 (columns 324..332).
  EXPECT_EQ(b.pose_dirs(4, 9 * 22 + 2), pd[4 * 459 + 9 * 36 + 2]);
}

TEST(BodyModelIo, EveryBadInputNamesTheFileAndKey) {
  {
    NpzArchive a = smpl_layout(24);
    a.erase("weights");
    EXPECT_NE(error_of(a).find("model.npz: missing key 'weights'"), std::string::npos) << error_of(a);
  }
  {
    NpzArchive a = smpl_layout(24);
    a["v_template"] = NpyArray::from_doubles(std::vector<double>(60 * 2), {60, 2});
    EXPECT_NE(error_of(a).find("model.npz:v_template: wrong shape (60, 2)"), std::string::npos) << error_of(a);
  }
  {
    NpzArchive a = smpl_layout(24);
    a["J_regressor"] = NpyArray::from_doubles(std::vector<double>(23 * 60), {23, 60});
    EXPECT_NE(error_of(a).find("model.npz:J_regressor: wrong shape (23, 60) (expected (24, 60))"), std::string::npos)
        << error_of(a);
  }
  {
    NpzArchive a = smpl_layout(24);
    auto kt = a["kintree_table"].to_int64();
    kt[5] = 40;
    a["kintree_table"] = NpyArray::from_int64(kt, {2, 24});
    EXPECT_NE(error_of(a).find("model.npz:kintree_table: parent 40 of joint 5 out of range"), std::string::npos)
        << error_of(a);
  }
  {
    NpzArchive a = smpl_layout(24);
    auto f = a["f"].to_int64();
    f[4] = 60;
    a["f"] = NpyArray::from_int64(f, a["f"].shape);
    EXPECT_NE(error_of(a).find("model.npz:f: vertex index 60 out of range"), std::string::npos) << error_of(a);
  }
  {
    NpzArchive a = smpl_layout(24);
    auto v = a["v_template"].to_doubles();
    v[10] = std::nan("");
    a["v_template"] = NpyArray::from_doubles(v, {60, 3});
    EXPECT_NE(error_of(a).find("model.npz:v_template: holds NaN"), std::string::npos) << error_of(a);
  }
  {
    NpzArchive a = smpl_layout(24);
    auto w = a["weights"].to_doubles();
    w[0] = 5.0;
    a["weights"] = NpyArray::from_doubles(w, {60, 24});
    EXPECT_NE(error_of(a).find("skinning weights of vertex 0 sum to"), std::string::npos) << error_of(a);
  }
  {
    NpzArchive a = smpl_layout(24);
    a["posedirs"] = NpyArray::from_doubles(std::vector<double>(60 * 3 * 10), {60, 3, 10});
    EXPECT_NE(error_of(a).find("model.npz:posedirs"), std::string::npos) << error_of(a);
  }
  {
    NpzArchive a = smpl_layout(24);
    const std::string meta = "{not json";
    a["imuposer_meta"] = NpyArray::from_bytes(
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(meta.data()), meta.size()),
        {static_cast<std::int64_t>(meta.size())});
    EXPECT_NE(error_of(a).find("model.npz:imuposer_meta: not valid JSON"), std::string::npos) << error_of(a);
  }
}

// Adds a raw member (any bytes) to an existing zip file, as numpy would write a string array.
void add_raw_member(const std::string& path, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  int err = 0;
  zip_t* z = zip_open(path.c_str(), 0, &err);
  ASSERT_NE(z, nullptr);
  zip_source_t* s = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
  ASSERT_GE(zip_file_add(z, name.c_str(), s, 0), 0);
  ASSERT_EQ(zip_close(z), 0);
}

TEST(BodyModelIo, ExtraStringMembersAsInSmplhFilesAreIgnored) {
  const auto dir = test::scratch_dir();
  const auto path = (dir / "model.npz").string();
  write_npz(path, smpl_layout(52, 80, 16));
  // SMPL-H's model.npz holds bs_type = 'lrotmin' as a numpy unicode array ('<U7').
  std::string header = "{'descr': '<U7', 'fortran_order': False, 'shape': (), }";
  while ((10 + header.size() + 1) % 64) header += ' ';
  header += '\n';
  std::vector<std::uint8_t> npy = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, static_cast<std::uint8_t>(header.size()), 0};
  npy.insert(npy.end(), header.begin(), header.end());
  npy.resize(npy.size() + 28, 0);
  add_raw_member(path, "bs_type.npy", npy);
  const BodyModel b = load_body_model(path);
  EXPECT_EQ(b.joint_count(), 24);
  const NpzArchive a = read_npz(path);
  const std::string e = test::error_of([&] { npz_get(a, "bs_type", path); });
  EXPECT_NE(e.find(path + ":bs_type: unsupported dtype '<U7'"), std::string::npos) << e;
}

TEST(BodyModelIo, MissingFileAndFolderErrors) {
  const auto dir = test::scratch_dir();
  try {
    load_body_model((dir / "absent.npz").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.npz: no such file"), std::string::npos);
  }
  const BodyModel b = body_model_from_npz(smpl_layout(24), "src");
  EXPECT_THROW(save_body_model(b, (dir / "no" / "such" / "x.npz").string()), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
}

}  // namespace
}  // namespace imuposer
