#include "imuposer/body/imu_site_placement.h"

#include <limits>

namespace imuposer {
namespace {

int nearest_vertex(const Vertices& V, const Eigen::Vector3d& target) {
  int best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (const double d = (V.row(i).transpose() - target).squaredNorm(); d < bd) {
      bd = d;
      best = static_cast<int>(i);
    }
  return best;
}

}  // namespace

std::map<std::string, int> place_imu_sites(const Vertices& V, const Vertices& J) {
  using V3 = Eigen::Vector3d;
  auto j = [&](int k) { return V3(J.row(k).transpose()); };
  const double top = V.col(1).maxCoeff();
  std::map<std::string, int> s;
  // Targets lie outside the skin, so the nearest vertex is on the intended side of the limb.
  s["lw"] = nearest_vertex(V, j(20) + V3(0.15 * (j(18) - j(20)).x(), 0.06, 0));
  s["rw"] = nearest_vertex(V, j(21) + V3(0.15 * (j(19) - j(21)).x(), 0.06, 0));
  s["lp"] = nearest_vertex(V, j(1) + 0.3 * (j(4) - j(1)) + V3(0.02, 0, 0.2));
  s["rp"] = nearest_vertex(V, j(2) + 0.3 * (j(5) - j(2)) + V3(-0.02, 0, 0.2));
  s["h"] = nearest_vertex(V, V3(j(15).x(), top + 0.3, j(15).z()));
  s["pelvis"] = nearest_vertex(V, j(0) + V3(0, 0, -0.3));
  return s;
}

}  // namespace imuposer
