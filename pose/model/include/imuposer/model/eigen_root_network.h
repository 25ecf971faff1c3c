// The root-motion network (pose_model.h; issue 31) one frame at a time, for the live mode: the causal LSTM's
// state is carried from frame to frame, so each tick costs one step (PoseModel::predict_root runs the same
// network over a whole sequence; tests/model hold the two equal within 1e-4). Float32, the LSTM kernels of
// the hand-written pose path (lstm_step.h).
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "imuposer/model/pose_model.h"

namespace imuposer {

class EigenRootNetwork {
 public:
  // InputError when the model has no root-motion network.
  explicit EigenRootNetwork(const PoseModel& model);
  ~EigenRootNetwork();
  // One frame of model input (60 floats) → its 5 root-motion outputs (contact probabilities, heading-frame
  // velocity m/s), the state carried to the next call.
  std::array<float, kRootOutputWidth> step(const float* input);
  // Back to the zero state of a sequence's first frame.
  void reset();

 private:
  struct Weights;
  std::unique_ptr<Weights> w_;
  std::vector<std::vector<float>> h_, c_;  // per layer
};

}  // namespace imuposer
