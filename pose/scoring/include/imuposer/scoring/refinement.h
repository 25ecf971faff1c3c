// Joint-rotation refinement (the paper's, after AvatarPoser): for each location that carries a device,
// the local rotations of the chain above its bone are adjusted so that the bone's global orientation
// matches the IMU's — wrist (site joint 18/19): shoulder and elbow; head (15): neck and head; pocket
// (1/2): the hip — through small axis-angle corrections x of those local rotations, minimizing
// |G_site(x) − R_imu|²_F + prior_weight · |x|² + smoothing_weight · |x − x_{t−1}|² (the prior keeps
// them near the network's prediction; the smoothing term near the previous frame's correction, so that
// the correction does not pass the IMU orientations' frame-to-frame noise on to the pose).
// Solved per frame by damped Gauss–Newton (Levenberg–Marquardt, central-difference Jacobian), each
// location starting from its previous frame's correction. The paper (and this project before) took a
// fixed number of Adam steps from zero instead: Adam's normalized steps stop wherever the last step
// lands, ±learning rate from the minimum, different for each frame, which multiplied jitter by 8.
#pragma once
#include <Eigen/Core>

#include <array>
#include <vector>

#include "imuposer/body/pose.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"

namespace imuposer {

struct RefineOptions {
  int iterations = 5;         // Gauss–Newton steps per frame and location (stops early once converged)
  double prior_weight = 0.1;  // weight of |correction|² against the orientation mismatch
  double damping = 1e-3;      // Levenberg–Marquardt damping added to JᵀJ
  // Weight of |correction − previous frame's correction|²: 3 kept refined jitter within 1.16× the
  // unrefined one on 18 test clips (0: 1.4–1.5×) with the device bones within 4° (0: 1.3°) and the same MPJVE.
  double smoothing_weight = 3;
};

// Refinement frame by frame, as a live system runs it: each call refines one pose against that frame's
// device orientations (sensor → world, lw rw lp rp h) for the locations in `present`, warm-started from
// the previous call's corrections (a location absent in between starts again from none).
class PoseRefiner {
 public:
  explicit PoseRefiner(const RefineOptions& options = {});  // OptionError for negative weights
  void refine(Pose& pose, const std::array<Eigen::Matrix3d, kLocationCount>& orientation, LocationSet present);

 private:
  RefineOptions o_;
  std::array<Eigen::VectorXd, kLocationCount> previous_;
};

// `poses` (24 SMPL local rotations each) and `imu` frame by frame (same count: InputError otherwise).
void refine_poses(std::vector<Pose>& poses, const ImuSequence& imu, LocationSet present,
                  const RefineOptions& options = {});

}  // namespace imuposer
