#include "imuposer/body/body_model_io.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/pickle.h"

namespace imuposer {
namespace {

constexpr int kSmplhJointCount = 52;
constexpr int kSmplVertexCount = 6890;

std::string shape_text(const std::vector<std::int64_t>& s) {
  std::ostringstream o;
  o << "(";
  for (std::size_t i = 0; i < s.size(); ++i) o << (i ? ", " : "") << s[i];
  o << (s.size() == 1 ? ",)" : ")");
  return o.str();
}

// The array `key` with exactly `rank` dimensions; `expect` describes the expected shape for errors.
const NpyArray& get_ranked(const NpzArchive& a, const std::string& key, std::size_t rank, const std::string& what,
                           const std::string& expect) {
  const NpyArray& arr = npz_get(a, key, what);
  if (arr.shape.size() != rank)
    throw InputError(what + ":" + key + ": wrong shape " + shape_text(arr.shape) + " (expected " + expect + ")");
  return arr;
}

std::vector<double> finite_doubles(const NpyArray& arr, const std::string& what, const std::string& key) {
  std::vector<double> d = arr.to_doubles();
  for (double x : d)
    if (!std::isfinite(x)) throw InputError(what + ":" + key + ": holds NaN or infinite values");
  return d;
}

SparseRows dense_to_sparse(const std::vector<double>& d, Eigen::Index rows, Eigen::Index cols) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c)
      if (const double x = d[r * cols + c]; x != 0.0) t.emplace_back(r, c, x);
  SparseRows m(rows, cols);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

std::vector<double> sparse_to_dense(const SparseRows& m) {
  std::vector<double> d(static_cast<std::size_t>(m.rows() * m.cols()), 0.0);
  for (Eigen::Index r = 0; r < m.outerSize(); ++r)
    for (SparseRows::InnerIterator it(m, r); it; ++it) d[r * m.cols() + it.col()] = it.value();
  return d;
}

// (V,3,K) blend shapes → (3V)×K.
Eigen::MatrixXd read_blend_shapes(const NpzArchive& a, const std::string& key, Eigen::Index V,
                                  const std::string& what) {
  const NpyArray& arr = get_ranked(a, key, 3, what, "(" + std::to_string(V) + ", 3, K)");
  if (arr.shape[0] != V || arr.shape[1] != 3)
    throw InputError(what + ":" + key + ": wrong shape " + shape_text(arr.shape) + " (expected (" + std::to_string(V) +
                     ", 3, K))");
  const std::vector<double> d = finite_doubles(arr, what, key);
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(d.data(), 3 * V,
                                                                                                  arr.shape[2]);
}

NpyArray blend_shapes_to_npy(const Eigen::MatrixXd& m) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
  return NpyArray::from_doubles(std::span<const double>(r.data(), r.size()), {m.rows() / 3, 3, m.cols()});
}

// Reduces a 52-joint SMPL-H body to SMPL's 24 joints (see the header).
void reduce_smplh_to_smpl(BodyModel& b) {
  const int V = b.vertex_count();
  // Every SMPL-H joint's weight goes to its slot: fingers of each hand into that hand's slot.
  auto slot_of = [](int j) {
    if (j < 22) return j;
    return j < smplh_joint_of_smpl_slot(23) ? 22 : 23;
  };
  std::vector<Eigen::Triplet<double>> w;
  for (int v = 0; v < V; ++v)
    for (SparseRows::InnerIterator it(b.skinning_weights, v); it; ++it)
      w.emplace_back(v, slot_of(static_cast<int>(it.col())), it.value());
  SparseRows weights(V, kSmplJointCount);
  weights.setFromTriplets(w.begin(), w.end());  // duplicates are summed
  std::vector<Eigen::Triplet<double>> r;
  for (int j = 0; j < kSmplJointCount; ++j) {
    const int src = smplh_joint_of_smpl_slot(j);
    for (SparseRows::InnerIterator it(b.joint_regressor, src); it; ++it) r.emplace_back(j, it.col(), it.value());
  }
  SparseRows regressor(kSmplJointCount, V);
  regressor.setFromTriplets(r.begin(), r.end());
  if (b.has_pose_dirs()) {
    Eigen::MatrixXd pd(3 * V, 9 * (kSmplJointCount - 1));
    for (int j = 1; j < kSmplJointCount; ++j) {
      const int src = smplh_joint_of_smpl_slot(j);
      pd.middleCols(9 * (j - 1), 9) = b.pose_dirs.middleCols(9 * (src - 1), 9);
    }
    b.pose_dirs = std::move(pd);
  }
  b.skinning_weights = std::move(weights);
  b.joint_regressor = std::move(regressor);
  b.parents.assign(kSmplParents.begin(), kSmplParents.end());
  b.joint_names.assign(kSmplJointNames.begin(), kSmplJointNames.end());
}

void apply_meta(BodyModel& b, const NpyArray& meta, const std::string& what) {
  const std::vector<std::int64_t> bytes = meta.to_int64();
  const std::string text(bytes.begin(), bytes.end());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception&) {
    throw InputError(what + ":imuposer_meta: not valid JSON");
  }
  try {
    b.name = j.value("name", b.name);
    b.licence = j.value("licence", b.licence);
    if (j.contains("joint_names")) b.joint_names = j["joint_names"].get<std::vector<std::string>>();
    if (j.contains("shape_names")) b.shape_names = j["shape_names"].get<std::vector<std::string>>();
    if (j.contains("sites")) {
      b.sites.clear();
      for (auto& [k, v] : j["sites"].items()) b.sites[k] = v.get<int>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what + ":imuposer_meta: unexpected content (" + std::string(e.what()) + ")");
  }
}

}  // namespace

BodyModel body_model_from_npz(const NpzArchive& a, const std::string& what) {
  BodyModel b;
  const NpyArray& vt = get_ranked(a, "v_template", 2, what, "(V, 3)");
  if (vt.shape[1] != 3)
    throw InputError(what + ":v_template: wrong shape " + shape_text(vt.shape) + " (expected (V, 3))");
  const Eigen::Index V = vt.shape[0];
  const std::vector<double> vd = finite_doubles(vt, what, "v_template");
  b.v_template = Eigen::Map<const Vertices>(vd.data(), V, 3);

  const NpyArray& f = get_ranked(a, "f", 2, what, "(F, 3)");
  if (f.shape[1] != 3) throw InputError(what + ":f: wrong shape " + shape_text(f.shape) + " (expected (F, 3))");
  const std::vector<std::int64_t> fd = f.to_int64();
  b.faces.resize(f.shape[0], 3);
  for (std::size_t i = 0; i < fd.size(); ++i) {
    if (fd[i] < 0 || fd[i] >= V)
      throw InputError(what + ":f: vertex index " + std::to_string(fd[i]) + " out of range (expected 0.." +
                       std::to_string(V - 1) + ")");
    b.faces.data()[i] = static_cast<int>(fd[i]);
  }

  const NpyArray& kt = get_ranked(a, "kintree_table", 2, what, "(2, J)");
  if (kt.shape[0] != 2)
    throw InputError(what + ":kintree_table: wrong shape " + shape_text(kt.shape) + " (expected (2, J))");
  const Eigen::Index J = kt.shape[1];
  const std::vector<std::int64_t> kd = kt.to_int64();
  b.parents.resize(J);
  for (Eigen::Index j = 0; j < J; ++j) {
    const std::int64_t p = kd[j];
    // Row 1 holds the joint ids; the root's parent is −1 or, in the official files, 2³²−1.
    if (kd[J + j] != j) throw InputError(what + ":kintree_table: joint ids must be 0..J−1 in order");
    b.parents[j] = (j == 0) ? -1 : static_cast<int>(p);
    if (j == 0 && p != -1 && p != 4294967295LL)
      throw InputError(what + ":kintree_table: the first joint must be the root (parent −1)");
    if (j > 0 && (p < 0 || p >= j))
      throw InputError(what + ":kintree_table: parent " + std::to_string(p) + " of joint " + std::to_string(j) +
                       " out of range");
  }

  const NpyArray& jr = get_ranked(a, "J_regressor", 2, what, "(J, V)");
  if (jr.shape[0] != J || jr.shape[1] != V)
    throw InputError(what + ":J_regressor: wrong shape " + shape_text(jr.shape) + " (expected (" + std::to_string(J) +
                     ", " + std::to_string(V) + "))");
  b.joint_regressor = dense_to_sparse(finite_doubles(jr, what, "J_regressor"), J, V);

  const NpyArray& w = get_ranked(a, "weights", 2, what, "(V, J)");
  if (w.shape[0] != V || w.shape[1] != J)
    throw InputError(what + ":weights: wrong shape " + shape_text(w.shape) + " (expected (" + std::to_string(V) + ", " +
                     std::to_string(J) + "))");
  b.skinning_weights = dense_to_sparse(finite_doubles(w, what, "weights"), V, J);

  if (a.count("shapedirs")) b.shape_dirs = read_blend_shapes(a, "shapedirs", V, what);
  if (a.count("posedirs")) {
    b.pose_dirs = read_blend_shapes(a, "posedirs", V, what);
    if (b.pose_dirs.cols() != 9 * (J - 1))
      throw InputError(what + ":posedirs: " + std::to_string(b.pose_dirs.cols()) +
                       " pose blend shapes (expected 9×(J−1) = " + std::to_string(9 * (J - 1)) + ")");
  }

  if (a.count("imuposer_meta")) {
    apply_meta(b, npz_get(a, "imuposer_meta", what), what);
  } else {
    b.name = J == kSmplhJointCount ? "SMPL-H" : "SMPL";
    b.licence = "see the model's own licence (SMPL/SMPL-H: non-commercial research licence)";
    if (J == kSmplhJointCount) reduce_smplh_to_smpl(b);
    if (b.joint_count() == kSmplJointCount)
      b.joint_names.assign(kSmplJointNames.begin(), kSmplJointNames.end());
    else
      for (int j = 0; j < b.joint_count(); ++j) b.joint_names.push_back("joint" + std::to_string(j));
    if (V == kSmplVertexCount)
      for (int s = 0; s < kSiteCount; ++s) b.sites[std::string(kSiteNames[s])] = kSmplSiteVertices[s];
  }
  validate_body_model(b, what);
  return b;
}

NpzArchive body_model_to_npz(const BodyModel& b) {
  NpzArchive a;
  const Eigen::Index V = b.vertex_count(), J = b.joint_count();
  a["v_template"] = NpyArray::from_doubles(std::span<const double>(b.v_template.data(), b.v_template.size()), {V, 3});
  std::vector<std::uint32_t> f(b.faces.data(), b.faces.data() + b.faces.size());
  a["f"] = NpyArray::from_uint32(f, {b.faces.rows(), 3});
  std::vector<std::int64_t> kt(2 * J);
  for (Eigen::Index j = 0; j < J; ++j) {
    kt[j] = j == 0 ? 4294967295LL : b.parents[j];  // as the official files store the root's parent
    kt[J + j] = j;
  }
  a["kintree_table"] = NpyArray::from_int64(kt, {2, J});
  a["J_regressor"] = NpyArray::from_doubles(sparse_to_dense(b.joint_regressor), {J, V});
  a["weights"] = NpyArray::from_doubles(sparse_to_dense(b.skinning_weights), {V, J});
  if (b.shape_dirs.size() > 0) a["shapedirs"] = blend_shapes_to_npy(b.shape_dirs);
  if (b.has_pose_dirs()) a["posedirs"] = blend_shapes_to_npy(b.pose_dirs);
  nlohmann::ordered_json meta;
  meta["name"] = b.name;
  meta["licence"] = b.licence;
  meta["joint_names"] = b.joint_names;
  meta["shape_names"] = b.shape_names;
  meta["sites"] = nlohmann::ordered_json::object();
  for (const auto& [k, v] : b.sites) meta["sites"][k] = v;
  const std::string text = meta.dump();
  a["imuposer_meta"] = NpyArray::from_bytes(
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
      {static_cast<std::int64_t>(text.size())});
  return a;
}

BodyModel load_body_model(const std::string& path) {
  if (lower_extension(path) == ".pkl") return body_model_from_pickle(path);
  return body_model_from_npz(read_npz(path), path);
}

BodyModel body_model_from_pickle(const std::string& path) {
  const Pickle p = read_pickle_file(path);
  // The official files hold v_template, f, J_regressor (scipy CSC), weights, kintree_table, shapedirs
  // (chumpy), posedirs and more (J, bs_style, …) that the body model does not need.
  return body_model_from_npz(p.arrays(), path);
}

void save_body_model(const BodyModel& body, const std::string& path) {
  validate_body_model(body, path);
  write_npz(path, body_model_to_npz(body));
}

BodyModel load_default_body() {
  const auto bytes = embedded_default_body_bytes();
  if (bytes.empty())
    throw InputError(
        "no default body was embedded at build time (run `imuposer body generate --out assets/bodies/default_body.npz` "
        "and rebuild)");
  return body_model_from_npz(read_npz_bytes(bytes, "<embedded default body>"), "<embedded default body>");
}

BodyModel load_body_or_default(const std::string& path) {
  return path.empty() ? load_default_body() : load_body_model(path);
}

}  // namespace imuposer
