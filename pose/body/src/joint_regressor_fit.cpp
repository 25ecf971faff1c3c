#include "imuposer/body/joint_regressor_fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <numeric>

namespace imuposer {
namespace {

constexpr int kMinCandidates = 8;
constexpr int kNearestFallback = 24;

std::vector<int> ring_candidates(const SparseRows& weights, const std::vector<int>& parents, int j, double mix) {
  std::vector<int> partners;
  if (parents[j] >= 0) partners.push_back(parents[j]);
  for (std::size_t c = 0; c < parents.size(); ++c)
    if (parents[c] == j) partners.push_back(static_cast<int>(c));
  std::vector<int> out;
  for (Eigen::Index v = 0; v < weights.rows(); ++v) {
    double wj = 0, wp = 0;
    for (SparseRows::InnerIterator it(weights, v); it; ++it) {
      if (it.col() == j) wj = it.value();
      if (std::find(partners.begin(), partners.end(), static_cast<int>(it.col())) != partners.end())
        wp = std::max(wp, it.value());
    }
    if (wj >= mix && wp >= mix) out.push_back(static_cast<int>(v));
  }
  return out;
}

std::vector<int> nearest_vertices(const Vertices& V, const Eigen::Vector3d& p, int k) {
  std::vector<int> idx(V.rows());
  std::iota(idx.begin(), idx.end(), 0);
  k = std::min<int>(k, static_cast<int>(idx.size()));
  std::partial_sort(idx.begin(), idx.begin() + k, idx.end(), [&](int a, int b) {
    const double da = (V.row(a).transpose() - p).squaredNorm(), db = (V.row(b).transpose() - p).squaredNorm();
    return da < db || (da == db && a < b);
  });
  idx.resize(k);
  return idx;
}

}  // namespace

SparseRows fit_joint_regressor(const Vertices& V, const SparseRows& weights, const std::vector<int>& parents,
                               const Vertices& joints, double mix) {
  const int J = static_cast<int>(parents.size());
  std::vector<Eigen::Triplet<double>> trip;
  for (int j = 0; j < J; ++j) {
    const Eigen::Vector3d p = joints.row(j).transpose();
    std::vector<int> cand = ring_candidates(weights, parents, j, mix);
    if (static_cast<int>(cand.size()) < kMinCandidates) cand = nearest_vertices(V, p, kNearestFallback);
    const int K = static_cast<int>(cand.size());
    // Constraints C a = d with C = [Vᵀ; 1ᵀ] (4 × K), d = [p; 1]; minimize ‖a − u‖ (u uniform) with a
    // small ridge: a = u + Cᵀ (C Cᵀ + λ I)⁻¹ (d − C u).
    Eigen::MatrixXd C(4, K);
    for (int i = 0; i < K; ++i) C.col(i) << V.row(cand[i]).transpose(), 1.0;
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(K, 1.0 / K);
    Eigen::Vector4d d;
    d << p, 1.0;
    Eigen::Matrix4d M = C * C.transpose();
    M.diagonal().array() += 1e-9 * M.trace();
    const Eigen::VectorXd a = u + C.transpose() * M.ldlt().solve(d - C * u);
    const double sum = a.sum();
    for (int i = 0; i < K; ++i) trip.emplace_back(j, cand[i], a[i] / sum);
  }
  SparseRows R(J, V.rows());
  R.setFromTriplets(trip.begin(), trip.end());
  return R;
}

}  // namespace imuposer
