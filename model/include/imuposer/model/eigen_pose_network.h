// A hand-written inference path over a PoseModel's weights (Eigen, float32): the same network, for
// the online case where only a window's last frame is needed. For that frame the second layer's
// backward direction has seen one step, so it runs one cell instead of 125; the first layer's two
// directions run on two threads; every input projection is one matrix product per window.
// Held equal to libtorch within 1e-4 by tests/model/eigen_pose_network_test.cpp.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "imuposer/model/pose_model.h"

namespace imuposer {

class EigenPoseNetwork {
 public:
  explicit EigenPoseNetwork(const PoseModel& model);

  // The whole sequence (frames × 60 → frames × 144), as PoseModel::predict_offline.
  ModelMatrix forward(const ModelMatrix& input) const;
  // Output (144) of the last frame of `window` (frames × 60, at most a window's length): one online
  // step, as PoseModel::predict_online's row for that frame.
  Eigen::VectorXf last_frame(const ModelMatrix& window) const;

 private:
  using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  struct Direction {
    Matrix w_ih, w_hh;      // 4H × in, 4H × H (gate order i, f, g, o)
    Eigen::VectorXf bias;   // b_ih + b_hh
  };
  // Hidden states (frames × H) of one direction over `x` (frames × in); reverse runs from the end.
  Matrix run(const Direction& d, const Matrix& x, bool reverse) const;
  Matrix first_layer_input(const ModelMatrix& input) const;

  int hidden_ = 0, layers_ = 0;
  Matrix w1_;                       // H × 60
  Eigen::VectorXf b1_;
  std::vector<Direction> forward_, backward_;  // per layer
  Matrix w2_;                       // 144 × 2H
  Eigen::VectorXf b2_;
};

}  // namespace imuposer
