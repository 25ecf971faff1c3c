#include "imuposer/scoring/mean_pose.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/motion/motion.h"
#include "imuposer/scoring/model_input.h"

namespace imuposer {

Pose mean_pose(const std::vector<std::string>& motion_files, HeadingMode heading) {
  if (motion_files.empty()) throw InputError("the mean pose needs motions (none given)");
  std::vector<Eigen::Matrix3d> sum(kSmplJointCount, Eigen::Matrix3d::Zero());
  long frames = 0;
  for (const std::string& file : motion_files) {
    const Motion recorded = read_amass_motion(file);
    const Motion m = resample(framed_as(recorded, heading), kModelFps);
    for (const Pose& p : m.frames)
      for (int j = 0; j < kSmplJointCount; ++j) sum[j] += p.rotations[j];
    frames += m.frame_count();
  }
  Pose out = identity_pose(kSmplJointCount);
  for (int j = 0; j < kSmplJointCount; ++j) {  // the rotation nearest the mean matrix (Frobenius): U Vᵀ, det +1
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum[j] / static_cast<double>(frames),
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
    out.rotations[j] = svd.matrixU() * d * svd.matrixV().transpose();
  }
  return out;
}

}  // namespace imuposer
