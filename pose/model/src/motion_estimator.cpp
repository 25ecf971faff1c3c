#include "imuposer/model/motion_estimator.h"

#include <algorithm>

#include "imuposer/model/eigen_pose_network.h"
#include "imuposer/scoring/model_input.h"
#include "imuposer/scoring/refinement.h"
#include "imuposer/scoring/root_motion.h"

namespace imuposer {

MotionEstimator::MotionEstimator(const PoseModel& model, const EstimateOptions& options)
    : model_(model), options_(options) {
  if (options_.online && !model_.is_torchscript()) eigen_ = std::make_unique<EigenPoseNetwork>(model_);
}

MotionEstimator::~MotionEstimator() = default;

Motion MotionEstimator::estimate(const ImuSequence& imu, LocationSet present, const std::string& what) const {
  const ModelMatrix in = model_input(imu, present, model_.acc_scale());
  check_model_input(in, what);
  ModelMatrix out;
  if (!options_.online) {
    out = model_.predict_offline(in);
  } else if (!eigen_) {
    out = model_.predict_online(in, options_.batch);
  } else {
    out.resize(in.rows(), kModelOutputWidth);
    SlidingWindowCache cache;
    for (Eigen::Index t = 0; t < in.rows(); ++t) {
      const Eigen::Index first = std::max<Eigen::Index>(0, t + 1 - kModelWindowFrames);
      out.row(t) = eigen_->last_frame(in.middleRows(first, t + 1 - first), &cache).transpose();
    }
  }
  Motion m;
  m.fps = kModelFps;
  m.frames = poses_from_model_output(out);
  if (options_.refine) refine_poses(m.frames, imu, present, options_.refinement);
  if (options_.root_body && model_.has_translation()) {
    const std::vector<Eigen::Vector3d> root = track_root(*options_.root_body, m.frames, model_.predict_root(in));
    for (std::size_t f = 0; f < root.size(); ++f) m.frames[f].translation = root[f];
  }
  return m;
}

Motion MotionEstimator::frame_motion(const Motion& motion) const {
  return framed_as(motion, model_.input_heading());
}

}  // namespace imuposer
