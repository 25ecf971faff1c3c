// The pose model's input and output layouts, as the official IMUPoser code has them.
//
// Input, per frame (60 floats): the five locations' accelerations (lw rw lp rp h, 3 each, m/s² divided by
// `acc_scale`, world frame), then their orientations (3×3 row-major each, sensor → world); a location
// without a device is all zeros (acceleration and orientation alike).
// Output, per frame (144 floats): SMPL's 24 local joint rotations in 6D (the first two columns of each
// rotation matrix, column after column), SMPL joint order.
// Root motion (issue 31; models with a root-motion network only), per frame (5 floats): the left and right
// feet's ground-contact probabilities (0–1; the balls of the feet, root_motion.h), then the root's velocity
// (x, y, z, m/s) in the heading frame of that frame's pelvis (the world turned about +Y so that the pelvis
// faces +Z: facing_angle, heading.h).
#pragma once
#include <Eigen/Core>

#include <vector>

#include "imuposer/body/pose.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"

namespace imuposer {

constexpr int kModelInputWidth = 60;
constexpr int kModelOutputWidth = 144;
constexpr int kRootOutputWidth = 5;
constexpr int kModelWindowFrames = 125;  // 5 s at 25 Hz: training windows and the online window
constexpr double kModelFps = 25.0;
constexpr double kDefaultAccScale = 30.0;

using ModelMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  // frames × width

// Frames × 60 model input of `imu`, with only the locations in `present` filled.
ModelMatrix model_input(const ImuSequence& imu, LocationSet present, double acc_scale = kDefaultAccScale);
// The IMUs of a model input (frames × 60; accelerations times `acc_scale`), at `fps`: model_input's inverse.
ImuSequence imu_from_model_input(const ModelMatrix& input, double acc_scale = kDefaultAccScale, double fps = kModelFps);
// Zeroes the columns of every location not in `present` (rows × 60, in place).
void mask_model_input(ModelMatrix& input, LocationSet present);
// Throws InputError naming `what` and the first bad frame when a value is NaN or infinite.
void check_model_input(const ModelMatrix& input, const std::string& what);

// Frames × 144 6D output → poses (24 local rotations each; translation zero).
std::vector<Pose> poses_from_model_output(const ModelMatrix& output);
// Poses → frames × 144 6D.
ModelMatrix model_output_from_poses(const std::vector<Pose>& poses);

}  // namespace imuposer
