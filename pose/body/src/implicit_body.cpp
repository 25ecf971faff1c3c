#include "imuposer/body/implicit_body.h"

#include <cmath>
#include <limits>

namespace imuposer {

BodyVolume BodyVolume::cone(Eigen::Vector3d a, Eigen::Vector3d b, double ra, double rb, int joint) {
  return {Kind::round_cone, a, b, ra, rb, joint};
}

BodyVolume BodyVolume::ellipsoid(Eigen::Vector3d centre, Eigen::Vector3d half, int joint) {
  return {Kind::ellipsoid, centre, half, 0, 0, joint};
}

double BodyVolume::distance(const Eigen::Vector3d& p) const {
  if (kind == Kind::ellipsoid) {
    const Eigen::Vector3d q = p - a;
    const double k0 = q.cwiseQuotient(b).norm();
    const double k1 = q.cwiseQuotient(b.cwiseProduct(b)).norm();
    if (k1 < 1e-12) return -b.minCoeff();
    return k0 * (k0 - 1.0) / k1;
  }
  // Round cone (two spheres and the cone tangent to both), after Quílez's exact formula.
  const Eigen::Vector3d ba = b - a, pa = p - a;
  const double l2 = ba.squaredNorm();
  const double rr = ra - rb;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr >= 0 ? 1.0 : -1.0) * rr * rr * x2;
  if ((z >= 0 ? 1.0 : -1.0) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - rb;
  if ((y >= 0 ? 1.0 : -1.0) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - ra;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - ra;
}

namespace {

// Exponential smooth minimum, order-independent: min(d) − k · ln Σ exp(−(d_i − min d) / k).
double smooth_min(const std::vector<double>& d, double k) {
  double dmin = std::numeric_limits<double>::infinity();
  for (double x : d) dmin = std::min(dmin, x);
  double s = 0;
  for (double x : d) s += std::exp(-(x - dmin) / k);
  return dmin - k * std::log(s);
}

}  // namespace

double ImplicitBody::value(const Eigen::Vector3d& p) const {
  thread_local std::vector<double> top;
  thread_local std::vector<std::vector<double>> groups;
  top.clear();
  groups.resize(group_blend.size());
  for (auto& g : groups) g.clear();
  for (const BodyVolume& v : volumes) {
    const double d = v.distance(p);
    if (v.group >= 0)
      groups[v.group].push_back(d);
    else
      top.push_back(d);
  }
  for (std::size_t g = 0; g < groups.size(); ++g)
    if (!groups[g].empty()) top.push_back(smooth_min(groups[g], group_blend[g]));
  return smooth_min(top, blend);
}

Eigen::Vector3d ImplicitBody::gradient(const Eigen::Vector3d& p, double h) const {
  Eigen::Vector3d g;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[c] = h;
    g[c] = (value(p + e) - value(p - e)) / (2 * h);
  }
  return g;
}

int ImplicitBody::nearest_volume(const Eigen::Vector3d& p) const {
  int best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < volumes.size(); ++i)
    if (const double d = volumes[i].distance(p); d < bd) {
      bd = d;
      best = static_cast<int>(i);
    }
  return best;
}

}  // namespace imuposer
