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

}  // namespace
}  // namespace imuposer
