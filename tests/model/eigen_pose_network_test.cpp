// The hand-written Eigen inference path equals libtorch on the same weights (within 1e-4).
#include "imuposer/model/eigen_pose_network.h"

#include <gtest/gtest.h>

#include "imuposer/model/pose_model.h"

namespace imuposer {
namespace {

TEST(EigenPoseNetwork, EqualsLibtorchOfflineAndOnline) {
  // 20: a last panel of 4 units (panels hold 16); every kernel this CPU runs.
  for (const int hidden : {16, 20, 96})
    for (const std::string& kernel : EigenPoseNetwork::available_kernels()) {
      const PoseModel model({hidden, 2, 0.2}, 11);
      const EigenPoseNetwork eigen(model, kernel);
      ASSERT_EQ(eigen.kernel_name(), kernel);
      std::srand(hidden);
      const ModelMatrix in = ModelMatrix::Random(kModelWindowFrames + 20, kModelInputWidth);
      const ModelMatrix torch_off = model.predict_offline(in), eigen_off = eigen.forward(in);
      EXPECT_LT((torch_off - eigen_off).cwiseAbs().maxCoeff(), 1e-4) << hidden;
      const ModelMatrix torch_on = model.predict_online(in);
      for (const int t : {0, 29, kModelWindowFrames - 1, kModelWindowFrames + 19}) {
        const int first = std::max(0, t + 1 - kModelWindowFrames);
        const Eigen::VectorXf e = eigen.last_frame(in.middleRows(first, t + 1 - first));
        EXPECT_LT((torch_on.row(t).transpose() - e).cwiseAbs().maxCoeff(), 1e-4) << hidden << " frame " << t;
      }
    }
}

// A SlidingWindowCache changes no result: windows grown and slid frame by frame (the online case), the
// same window twice, a window with one earlier row changed (a device's data masked out), a shorter one,
// a turned ring grown.
TEST(EigenPoseNetwork, TheSlidingWindowCacheChangesNoResult) {
  for (const std::string& kernel : EigenPoseNetwork::available_kernels()) {
    const PoseModel model({20, 2, 0.2}, 5);
    const EigenPoseNetwork eigen(model, kernel, kernel == "portable" ? 1 : 2);
    std::srand(3);
    ModelMatrix in = ModelMatrix::Random(kModelWindowFrames + 30, kModelInputWidth);
    SlidingWindowCache cache;
    const auto same = [&](const ModelMatrix& window, const std::string& what) {
      const Eigen::VectorXf plain = eigen.last_frame(window), cached = eigen.last_frame(window, &cache);
      EXPECT_LT((plain - cached).cwiseAbs().maxCoeff(), 1e-6) << kernel << " " << what;
    };
    for (int t = 0; t < in.rows(); ++t) {
      const int first = std::max(0, t + 1 - kModelWindowFrames);
      same(in.middleRows(first, t + 1 - first), "frame " + std::to_string(t));
    }
    const ModelMatrix last = in.bottomRows(kModelWindowFrames);
    same(last, "the same window again");
    ModelMatrix changed = last;
    changed.row(40).setZero();
    same(changed, "an earlier row changed");
    same(changed.bottomRows(60), "a shorter window");
    same(changed, "back to the full window");
    EXPECT_EQ(cache.window, changed);
    EXPECT_EQ(cache.gates[0].rows(), kModelWindowFrames);
    // The gates are a ring: shorter windows slid (the ring turned), then one grown by a frame.
    for (int k = 0; k < 5; ++k) same(in.middleRows(k, 50), "a 50-frame window slid " + std::to_string(k));
    EXPECT_NE(cache.first, 0) << kernel;
    same(in.middleRows(4, 51), "the slid ring grown by a frame");
    same(in.middleRows(5, 51), "and slid again");
    for (int k = 6; k < 6 + 60; ++k) same(in.middleRows(k, 51), "round the ring " + std::to_string(k));  // wraps
    for (int k = 0; k < 3; ++k) same(in.middleRows(k, 1), "a one-frame window " + std::to_string(k));
    // It was used: every slid or grown window reused all but its newest row.
    EXPECT_GE(cache.reused_rows, (kModelWindowFrames - 1) * (kModelWindowFrames + 30 - 1) / 2) << kernel;
    // Another network's cache is not reused (here: another hidden size, whose gates would not fit).
    const PoseModel other({16, 2, 0.2}, 5);
    const EigenPoseNetwork eigen16(other, kernel, 1);
    const long before = cache.reused_rows;
    EXPECT_LT((eigen16.last_frame(changed, &cache) - eigen16.last_frame(changed)).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_EQ(cache.reused_rows, before);
  }
}

// fp16 recurrent weights: every kernel gives the same (1e-5; only the summation order differs), and
// the outputs stay near float32's — on random weights and inputs (a harsher case than a trained model's
// smooth inputs), within 5e-3 of 6D-rotation outputs in [−1, 1].
TEST(EigenPoseNetwork, Fp16RecurrentWeightsStayNearFloat32) {
  for (const int hidden : {20, 96}) {
    const PoseModel model({hidden, 2, 0.2}, 13);
    std::srand(hidden + 1);
    const ModelMatrix in = ModelMatrix::Random(kModelWindowFrames, kModelInputWidth);
    const Eigen::VectorXf full = EigenPoseNetwork(model, "portable", 1).last_frame(in);
    const Eigen::VectorXf half_portable =
        EigenPoseNetwork(model, "portable", 1, EigenPoseNetwork::Recurrent::fp16).last_frame(in);
    const double moved = (full - half_portable).cwiseAbs().maxCoeff();
    EXPECT_LT(moved, 5e-3) << hidden;
    EXPECT_GT(moved, 0) << hidden;  // the weights really are rounded
    for (const std::string& kernel : EigenPoseNetwork::available_kernels()) {
      const EigenPoseNetwork half(model, kernel, 2, EigenPoseNetwork::Recurrent::fp16);
      EXPECT_LT((half.last_frame(in) - half_portable).cwiseAbs().maxCoeff(), 1e-5) << kernel << " " << hidden;
      EXPECT_LT((half.forward(in).bottomRows(1).transpose() - full).cwiseAbs().maxCoeff(), 5e-3) << kernel;
    }
  }
}

}  // namespace
}  // namespace imuposer
