#include "imuposer/scoring/model_input.h"

#include <cmath>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"

namespace imuposer {

ModelMatrix model_input(const ImuSequence& imu, LocationSet present, double acc_scale) {
  ModelMatrix in = ModelMatrix::Zero(imu.frame_count(), kModelInputWidth);
  for (int f = 0; f < imu.frame_count(); ++f)
    for (int l = 0; l < kLocationCount; ++l) {
      if (!present.has(static_cast<Location>(l))) continue;
      for (int c = 0; c < 3; ++c) in(f, 3 * l + c) = static_cast<float>(imu.acceleration[f][l][c] / acc_scale);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) in(f, 15 + 9 * l + 3 * r + c) = static_cast<float>(imu.orientation[f][l](r, c));
    }
  return in;
}

ImuSequence imu_from_model_input(const ModelMatrix& input, double acc_scale, double fps) {
  ImuSequence imu;
  imu.fps = fps;
  imu.acceleration.resize(static_cast<std::size_t>(input.rows()));
  imu.orientation.resize(static_cast<std::size_t>(input.rows()));
  for (Eigen::Index f = 0; f < input.rows(); ++f)
    for (int l = 0; l < kLocationCount; ++l) {
      imu.acceleration[f][l] = input.row(f).segment(3 * l, 3).transpose().cast<double>() * acc_scale;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) imu.orientation[f][l](r, c) = input(f, 15 + 9 * l + 3 * r + c);
    }
  return imu;
}

void mask_model_input(ModelMatrix& input, LocationSet present) {
  for (int l = 0; l < kLocationCount; ++l) {
    if (present.has(static_cast<Location>(l))) continue;
    input.middleCols(3 * l, 3).setZero();
    input.middleCols(15 + 9 * l, 9).setZero();
  }
}

void check_model_input(const ModelMatrix& input, const std::string& what) {
  if (input.cols() != kModelInputWidth)
    throw InputError(what + ": IMU input has " + std::to_string(input.cols()) + " values per frame, the model takes " +
                     std::to_string(kModelInputWidth));
  if (input.rows() == 0) throw InputError(what + ": no IMU frames");
  for (Eigen::Index f = 0; f < input.rows(); ++f)
    if (!input.row(f).allFinite())
      throw InputError(what + ": frame " + std::to_string(f) + " has a NaN or infinite IMU value");
}

std::vector<Pose> poses_from_model_output(const ModelMatrix& output) {
  std::vector<Pose> poses(output.rows());
  for (Eigen::Index f = 0; f < output.rows(); ++f) {
    poses[f].rotations.resize(kSmplJointCount);
    for (int j = 0; j < kSmplJointCount; ++j) {
      Eigen::Matrix<double, 6, 1> sixd;
      for (int k = 0; k < 6; ++k) sixd[k] = output(f, 6 * j + k);
      poses[f].rotations[j] = sixd_to_matrix(sixd);
    }
  }
  return poses;
}

ModelMatrix model_output_from_poses(const std::vector<Pose>& poses) {
  ModelMatrix out(static_cast<Eigen::Index>(poses.size()), kModelOutputWidth);
  for (std::size_t f = 0; f < poses.size(); ++f)
    for (int j = 0; j < kSmplJointCount; ++j) {
      const auto sixd = matrix_to_6d(poses[f].rotations[j]);
      for (int k = 0; k < 6; ++k) out(static_cast<Eigen::Index>(f), 6 * j + k) = static_cast<float>(sixd[k]);
    }
  return out;
}

}  // namespace imuposer
