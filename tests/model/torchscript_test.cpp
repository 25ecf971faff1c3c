// TorchScript modules as pose models: the module written by save_torchscript (the structure of the
// documented export: `Export` holding the official `RNN` as `net`) runs here with the same output as
// the model file, and its weights are taken over; modules of other shapes or names are handled as
// pose_model.h says. The odd modules are written here with libtorch's script compiler.
#include <gtest/gtest.h>
#include <torch/script.h>

#include <filesystem>
#include <fstream>

#include "imuposer/model/eigen_pose_network.h"
#include "imuposer/model/pose_model.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

TEST(TorchScript, ExportedModelRunsAndKeepsItsWeights) {
  const fs::path dir = test::scratch_dir();
  const PoseModel model({24, 2, 0.2}, 5);
  const std::string path = (dir / "model.pt").string();
  model.save_torchscript(path);
  const PoseModel script = PoseModel::load(path);
  EXPECT_TRUE(script.is_torchscript());
  EXPECT_EQ(script.architecture().hidden, 24);
  EXPECT_EQ(script.architecture().layers, 2);
  EXPECT_EQ(script.parameter_count(), model.parameter_count());
  const ModelMatrix in = test::random_model_input(kModelWindowFrames + 10, 3);
  EXPECT_LT((script.predict_offline(in) - model.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((script.predict_online(in).bottomRows(3) - model.predict_online(in).bottomRows(3)).cwiseAbs().maxCoeff(),
            1e-5);
  // Its weights (prefix "net.") feed the Eigen path and convert to a model file.
  const EigenPoseNetwork eigen(script);
  EXPECT_LT((eigen.forward(in) - model.predict_offline(in)).cwiseAbs().maxCoeff(), 1e-4);
  script.save((dir / "converted.npz").string());
  EXPECT_LT((PoseModel::load((dir / "converted.npz").string()).predict_offline(in) - model.predict_offline(in))
                .cwiseAbs()
                .maxCoeff(),
            1e-6);
}

void save_module(const std::string& path, const std::string& source, int hidden_rows) {
  torch::jit::Module m("__torch__.test.Odd");
  m.register_parameter("weight", torch::ones({hidden_rows, kModelInputWidth}) * 0.01, false);
  m.define(source);
  m.save(path);
}

TEST(TorchScript, OtherModulesRunOrAreRefusedClearly) {
  const fs::path dir = test::scratch_dir();
  // Right shapes, other parameter names, a tuple result: runs; its weights are not available.
  const std::string odd = (dir / "odd.pt").string();
  save_module(odd, "def forward(self, x):\n    return (torch.matmul(x, self.weight.t()), x)\n", kModelOutputWidth);
  const PoseModel m = PoseModel::load(odd);
  const ModelMatrix in = test::random_model_input(7, 1);
  const ModelMatrix out = m.predict_offline(in);
  ASSERT_EQ(out.rows(), 7);
  EXPECT_NEAR(out(2, 5), in.row(2).sum() * 0.01f, 1e-5);
  EXPECT_NE(error_of([&] { m.weights(); }).find("do not carry the official names"), std::string::npos);
  EXPECT_NE(error_of([&] { EigenPoseNetwork e(m); }).find("do not carry the official names"), std::string::npos);
  // The wrong output width.
  const std::string narrow = (dir / "narrow.pt").string();
  save_module(narrow, "def forward(self, x):\n    return torch.matmul(x, self.weight.t())\n", 72);
  EXPECT_NE(
      error_of([&] {
        PoseModel::load(narrow);
      }).find("narrow.pt: forward(x) with x of shape (1, 3, 60) gave (1, 3, 72); the pose model gives (1, 3, 144)"),
      std::string::npos);
  // A forward that fails, and a file that is not TorchScript.
  const std::string broken = (dir / "broken.pt").string();
  save_module(broken, "def forward(self, x):\n    return torch.matmul(x, self.weight)\n", kModelOutputWidth);
  EXPECT_NE(error_of([&] { PoseModel::load(broken); }).find("broken.pt: forward(x) with x of shape (1, 3, 60) failed"),
            std::string::npos);
  const std::string junk = (dir / "junk.pt").string();
  std::ofstream(junk) << "not a module";
  EXPECT_NE(error_of([&] { PoseModel::load(junk); }).find("junk.pt: not a TorchScript module"), std::string::npos);
}

}  // namespace
}  // namespace imuposer
