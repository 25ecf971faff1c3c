#include "imuposer/body/surface_nets.h"

#include <array>
#include <cmath>
#include <vector>

namespace imuposer {

void surface_nets(const std::function<double(const Eigen::Vector3d&)>& field, const Eigen::Vector3d& lo,
                  const Eigen::Vector3d& hi, double h, Vertices& V, Faces& F) {
  const Eigen::Array3i n = (((hi - lo) / h).array().ceil().cast<int>() + 1).max(2);
  auto node = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * n[1] + j) * n[0] + i; };
  auto pos = [&](int i, int j, int k) { return Eigen::Vector3d(lo + h * Eigen::Vector3d(i, j, k)); };
  std::vector<double> f(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) f[node(i, j, k)] = field(pos(i, j, k));

  // Cells are indexed like their lowest node; −1 = no vertex.
  std::vector<int> cell_vertex(f.size(), -1);
  std::vector<Eigen::Vector3d> verts;
  static constexpr std::array<std::array<int, 6>, 12> kEdges = {{{0, 0, 0, 1, 0, 0},
                                                                 {0, 1, 0, 1, 1, 0},
                                                                 {0, 0, 1, 1, 0, 1},
                                                                 {0, 1, 1, 1, 1, 1},
                                                                 {0, 0, 0, 0, 1, 0},
                                                                 {1, 0, 0, 1, 1, 0},
                                                                 {0, 0, 1, 0, 1, 1},
                                                                 {1, 0, 1, 1, 1, 1},
                                                                 {0, 0, 0, 0, 0, 1},
                                                                 {1, 0, 0, 1, 0, 1},
                                                                 {0, 1, 0, 0, 1, 1},
                                                                 {1, 1, 0, 1, 1, 1}}};
  for (int k = 0; k + 1 < n[2]; ++k)
    for (int j = 0; j + 1 < n[1]; ++j)
      for (int i = 0; i + 1 < n[0]; ++i) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int crossings = 0;
        for (const auto& e : kEdges) {
          const double fa = f[node(i + e[0], j + e[1], k + e[2])], fb = f[node(i + e[3], j + e[4], k + e[5])];
          if ((fa < 0) == (fb < 0)) continue;
          const double t = fa / (fa - fb);
          sum += (1 - t) * pos(i + e[0], j + e[1], k + e[2]) + t * pos(i + e[3], j + e[4], k + e[5]);
          ++crossings;
        }
        if (crossings == 0) continue;
        cell_vertex[node(i, j, k)] = static_cast<int>(verts.size());
        verts.push_back(sum / crossings);
      }

  std::vector<std::array<int, 3>> tris;
  auto emit = [&](int a, int b, int c, int d) {
    // Split along the shorter diagonal for better-shaped triangles.
    if ((verts[a] - verts[c]).squaredNorm() <= (verts[b] - verts[d]).squaredNorm()) {
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    } else {
      tris.push_back({a, b, d});
      tris.push_back({b, c, d});
    }
  };
  auto cv = [&](int i, int j, int k) { return cell_vertex[node(i, j, k)]; };
  for (int k = 1; k + 1 < n[2]; ++k)
    for (int j = 1; j + 1 < n[1]; ++j)
      for (int i = 1; i + 1 < n[0]; ++i) {
        const bool inside = f[node(i, j, k)] < 0;
        // Edge along +x to (i+1, j, k): cells around it in the (y, z) plane, counter-clockwise about +x.
        if (inside != (f[node(i + 1, j, k)] < 0)) {
          std::array<int, 4> q = {cv(i, j - 1, k - 1), cv(i, j, k - 1), cv(i, j, k), cv(i, j - 1, k)};
          if (inside)
            emit(q[0], q[1], q[2], q[3]);
          else
            emit(q[3], q[2], q[1], q[0]);
        }
        // Edge along +y: (z, x) plane, counter-clockwise about +y.
        if (inside != (f[node(i, j + 1, k)] < 0)) {
          std::array<int, 4> q = {cv(i - 1, j, k - 1), cv(i - 1, j, k), cv(i, j, k), cv(i, j, k - 1)};
          if (inside)
            emit(q[0], q[1], q[2], q[3]);
          else
            emit(q[3], q[2], q[1], q[0]);
        }
        // Edge along +z: (x, y) plane, counter-clockwise about +z.
        if (inside != (f[node(i, j, k + 1)] < 0)) {
          std::array<int, 4> q = {cv(i - 1, j - 1, k), cv(i, j - 1, k), cv(i, j, k), cv(i - 1, j, k)};
          if (inside)
            emit(q[0], q[1], q[2], q[3]);
          else
            emit(q[3], q[2], q[1], q[0]);
        }
      }

  V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (std::size_t v = 0; v < verts.size(); ++v) V.row(static_cast<Eigen::Index>(v)) = verts[v].transpose();
  F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int c = 0; c < 3; ++c) F(static_cast<Eigen::Index>(t), c) = tris[t][c];
}

}  // namespace imuposer
