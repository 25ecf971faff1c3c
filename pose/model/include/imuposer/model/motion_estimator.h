// The one inference pipeline that `predict`, `eval` and `report` share: IMUs → model input masked to
// the locations present (model_input.h) → its check (frames, width, finite values) → the network,
// offline or online → 25 Hz poses → optional joint-rotation refinement towards the IMU orientations.
#pragma once
#include <memory>
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/motion/motion.h"
#include "imuposer/scoring/refinement.h"

namespace imuposer {

class EigenPoseNetwork;

struct EstimateOptions {
  bool online = false;  // each frame from its 125-frame window's last frame (what a live system does); else the whole
                        // sequence at once
  bool refine = false;  // refinement.h on the predicted poses
  int batch = 64;       // online windows per libtorch forward (TorchScript modules without official names only)
  RefineOptions refinement;  // its weights, when `refine`
  // Root motion (issue 31): when set and the model has a root-motion network, each predicted frame carries the
  // root's translation tracked on this body (root_motion.h's RootTracker: x = z = 0 at the first frame, the
  // lowest foot vertex on y = 0); else translation zero. Causal, so online and offline agree. Must outlive the
  // estimator.
  const BodyModel* root_body = nullptr;
};

class MotionEstimator {
 public:
  // Keeps a reference to `model` (it must outlive the estimator). Online inference runs the
  // hand-written path (eigen_pose_network.h: equal to libtorch within 1e-4, ~10× faster per window)
  // where the weights are known, libtorch's batched windows for other TorchScript modules.
  MotionEstimator(const PoseModel& model, const EstimateOptions& options);
  ~MotionEstimator();
  MotionEstimator(const MotionEstimator&) = delete;
  MotionEstimator& operator=(const MotionEstimator&) = delete;

  // The predicted motion (25 Hz, one frame per IMU frame). `present`: the locations carrying a
  // device (others masked). InputError naming `what` (the IMU's source) for no frames, a wrong
  // width or a NaN/infinite value.
  Motion estimate(const ImuSequence& imu, LocationSet present, const std::string& what) const;

  // A recorded motion framed as the model expects it before IMUs are synthesized from it (and it is
  // scored against): turned to face +Z at its start for a calibrated model (PoseModel::input_heading),
  // as it is otherwise. `eval`, `report` and `predict --motion` all go through this.
  Motion frame_motion(const Motion& motion) const;

 private:
  const PoseModel& model_;
  EstimateOptions options_;
  std::unique_ptr<EigenPoseNetwork> eigen_;
};

}  // namespace imuposer
