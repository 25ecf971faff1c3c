#include "imuposer/body/skinning_weights_diffusion.h"

#include <algorithm>
#include <numeric>

namespace imuposer {

std::vector<std::vector<int>> vertex_neighbours(int vertex_count, const Faces& F) {
  std::vector<std::vector<int>> nb(vertex_count);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      nb[F(t, c)].push_back(F(t, (c + 1) % 3));
      nb[F(t, c)].push_back(F(t, (c + 2) % 3));
    }
  for (auto& n : nb) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return nb;
}

SparseRows diffuse_skinning_weights(const Vertices& V, const Faces& F, const std::vector<int>& joint_of,
                                    int joint_count, int iterations, int max_influences, double min_weight) {
  const int nv = static_cast<int>(V.rows());
  const auto nb = vertex_neighbours(nv, F);
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(nv, joint_count);
  for (int v = 0; v < nv; ++v) w(v, joint_of[v]) = 1.0;
  Eigen::MatrixXd next(nv, joint_count);
  for (int it = 0; it < iterations; ++it) {
    for (int v = 0; v < nv; ++v) {
      if (nb[v].empty()) {
        next.row(v) = w.row(v);
        continue;
      }
      Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(joint_count);
      for (int u : nb[v]) mean += w.row(u);
      next.row(v) = 0.5 * w.row(v) + (0.5 / static_cast<double>(nb[v].size())) * mean;
    }
    w.swap(next);
  }
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<int> order(joint_count);
  for (int v = 0; v < nv; ++v) {
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return w(v, a) > w(v, b); });
    double sum = 0;
    int kept = 0;
    for (; kept < max_influences && kept < joint_count; ++kept) {
      if (w(v, order[kept]) < min_weight) break;
      sum += w(v, order[kept]);
    }
    for (int k = 0; k < kept; ++k) trip.emplace_back(v, order[k], w(v, order[k]) / sum);
  }
  SparseRows out(nv, joint_count);
  out.setFromTriplets(trip.begin(), trip.end());
  return out;
}

}  // namespace imuposer
