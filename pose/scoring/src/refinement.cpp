#include "imuposer/scoring/refinement.h"

#include <Eigen/Cholesky>

#include <array>
#include <cmath>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/option_error.h"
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

PoseRefiner::PoseRefiner(const RefineOptions& options) : o_(options) {
  if (!(o_.prior_weight >= 0 && o_.smoothing_weight >= 0))
    throw OptionError("refine_weights", "\x1f: the prior and smoothing weights must be >= 0");
}

void PoseRefiner::refine(Pose& pose, const std::array<Eigen::Matrix3d, kLocationCount>& orientation,
                         LocationSet present) {
  constexpr double kStep = 1e-6;
  // Residual r(x) = (vec(G(x) − T), √prior · x): its squared norm is the loss of refinement.h.
  const double prior = std::sqrt(o_.prior_weight), smooth = std::sqrt(o_.smoothing_weight);
  for (int l = 0; l < kLocationCount; ++l) {
    const Location loc = static_cast<Location>(l);
    if (!present.has(loc)) {
      previous_[l].resize(0);  // a device that left: its next visit starts from no correction
      continue;
    }
    const std::vector<int> chain = chain_of(loc);
    const int site = kSiteOrientationJoints[l];
    const Eigen::Matrix3d target = orientation[l];
    std::vector<Eigen::Matrix3d> base;
    for (const int j : chain) base.push_back(pose.rotations[j]);
    const int n = static_cast<int>(3 * chain.size());
    // Warm start from the previous frame's correction: consecutive frames then land on the same
    // branch of the minimum, so refined poses stay as smooth as the network's.
    const Eigen::VectorXd x_prev = previous_[l].size() == n ? previous_[l] : Eigen::VectorXd::Zero(n);
    auto residual = [&](const Eigen::VectorXd& d) {
      Pose p = pose;
      for (std::size_t k = 0; k < chain.size(); ++k)
        p.rotations[chain[k]] = base[k] * axis_angle_to_matrix(d.segment<3>(3 * k));
      Eigen::VectorXd r(9 + 2 * n);
      const Eigen::Matrix3d e = global_rotation(p, site) - target;
      r.head<9>() = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(e.data());
      r.segment(9, n) = prior * d;
      r.tail(n) = smooth * (d - x_prev);
      return r;
    };
    Eigen::VectorXd x = x_prev;
    for (int it = 0; it < o_.iterations; ++it) {
      const Eigen::VectorXd r = residual(x);
      Eigen::MatrixXd jac(9 + 2 * n, n);
      for (int k = 0; k < n; ++k) {
        Eigen::VectorXd a = x, b = x;
        a[k] += kStep;
        b[k] -= kStep;
        jac.col(k) = (residual(a) - residual(b)) / (2 * kStep);
      }
      const Eigen::MatrixXd h = jac.transpose() * jac + o_.damping * Eigen::MatrixXd::Identity(n, n);
      const Eigen::VectorXd step = h.ldlt().solve(-jac.transpose() * r);
      x += step;
      if (step.norm() < 1e-9) break;
    }
    previous_[l] = x;
    for (std::size_t k = 0; k < chain.size(); ++k)
      pose.rotations[chain[k]] = base[k] * axis_angle_to_matrix(x.segment<3>(3 * k));
  }
}

void refine_poses(std::vector<Pose>& poses, const ImuSequence& imu, LocationSet present, const RefineOptions& o) {
  if (static_cast<int>(poses.size()) != imu.frame_count())
    throw InputError("refinement: " + std::to_string(poses.size()) + " poses but " + std::to_string(imu.frame_count()) +
                     " IMU frames");
  PoseRefiner refiner(o);
  for (std::size_t f = 0; f < poses.size(); ++f) refiner.refine(poses[f], imu.orientation[f], present);
}

}  // namespace imuposer
