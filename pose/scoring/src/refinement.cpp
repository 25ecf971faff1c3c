#include "imuposer/scoring/refinement.h"

#include <array>
#include <cmath>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"

namespace imuposer {
namespace {

// Location → the joints whose local rotations are adjusted (the chain above the site's bone, top
// first), ending with the site joint itself.
std::vector<int> chain_of(Location l) {
  switch (l) {
    case Location::lw:
      return {16, 18};
    case Location::rw:
      return {17, 19};
    case Location::lp:
      return {1};
    case Location::rp:
      return {2};
    case Location::h:
      return {12, 15};
  }
  return {};
}

Eigen::Matrix3d global_rotation(const Pose& p, int joint) {
  Eigen::Matrix3d g = p.rotations[joint];
  for (int j = kSmplParents[joint]; j >= 0; j = kSmplParents[j]) g = p.rotations[j] * g;
  return g;
}

}  // namespace

void refine_poses(std::vector<Pose>& poses, const ImuSequence& imu, LocationSet present, const RefineOptions& o) {
  if (static_cast<int>(poses.size()) != imu.frame_count())
    throw InputError("refinement: " + std::to_string(poses.size()) + " poses but " + std::to_string(imu.frame_count()) +
                     " IMU frames");
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8, kStep = 1e-5;
  for (std::size_t f = 0; f < poses.size(); ++f) {
    Pose& pose = poses[f];
    for (int l = 0; l < kLocationCount; ++l) {
      const Location loc = static_cast<Location>(l);
      if (!present.has(loc)) continue;
      const std::vector<int> chain = chain_of(loc);
      const int site = kSiteOrientationJoints[l];
      const Eigen::Matrix3d target = imu.orientation[f][l];
      const std::vector<Eigen::Matrix3d> base = [&] {
        std::vector<Eigen::Matrix3d> b;
        for (const int j : chain) b.push_back(pose.rotations[j]);
        return b;
      }();
      const int n = static_cast<int>(3 * chain.size());
      Eigen::VectorXd x = Eigen::VectorXd::Zero(n), m = Eigen::VectorXd::Zero(n), v = Eigen::VectorXd::Zero(n);
      auto loss = [&](const Eigen::VectorXd& d) {
        Pose p = pose;
        for (std::size_t k = 0; k < chain.size(); ++k)
          p.rotations[chain[k]] = base[k] * axis_angle_to_matrix(d.segment<3>(3 * k));
        return (global_rotation(p, site) - target).squaredNorm() + o.prior_weight * d.squaredNorm();
      };
      for (int it = 1; it <= o.iterations; ++it) {
        Eigen::VectorXd g(n);
        for (int k = 0; k < n; ++k) {
          Eigen::VectorXd a = x, b = x;
          a[k] += kStep;
          b[k] -= kStep;
          g[k] = (loss(a) - loss(b)) / (2 * kStep);
        }
        m = kBeta1 * m + (1 - kBeta1) * g;
        v = kBeta2 * v + (1 - kBeta2) * g.cwiseProduct(g);
        const Eigen::VectorXd mh = m / (1 - std::pow(kBeta1, it)), vh = v / (1 - std::pow(kBeta2, it));
        x -= o.learning_rate * mh.cwiseQuotient((vh.array().sqrt() + kEps).matrix());
      }
      for (std::size_t k = 0; k < chain.size(); ++k)
        pose.rotations[chain[k]] = base[k] * axis_angle_to_matrix(x.segment<3>(3 * k));
    }
  }
}

}  // namespace imuposer
