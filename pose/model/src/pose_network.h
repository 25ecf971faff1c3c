// The libtorch module behind PoseModel (internal to the model library; the only header that
// includes torch, so that only a few translation units pay for it).
#pragma once
#include <torch/script.h>
#include <torch/torch.h>

#include <optional>
#include <string>

#include "imuposer/model/pose_model.h"

namespace imuposer {

struct PoseNetworkImpl : torch::nn::Module {
  // The pose network (144 outputs, bidirectional), or with other `outputs` and `bidirectional` = false the
  // causal root-motion network (pose_model.h; issue 31), which has the same layers.
  PoseNetworkImpl(int hidden, int layers, double dropout, int outputs = kModelOutputWidth, bool bidirectional = true);
  // x: B × T × 60 → B × T × outputs (every sequence T frames long).
  torch::Tensor forward(const torch::Tensor& x);

  torch::nn::Dropout dropout{nullptr};
  torch::nn::Linear linear1{nullptr}, linear2{nullptr};
  torch::nn::LSTM rnn{nullptr};
};
TORCH_MODULE(PoseNetwork);

struct PoseModel::Impl {
  ModelArchitecture architecture;
  PoseNetwork network{nullptr};
  std::string metadata = "{}";
  HeadingMode input_heading = HeadingMode::as_recorded;  // from metadata's input_heading (pose_model.h)
  double acc_scale = kDefaultAccScale;
  // A loaded TorchScript module (pose_model.h): it runs inference instead of `network`, whose
  // weights are valid only when `weights_known`.
  std::optional<torch::jit::Module> script;
  bool weights_known = true;
  // The root-motion network (issue 31; null: the model has none), weights under "translation." in the file.
  PoseNetwork translation{nullptr};
  TranslationArchitecture translation_architecture;
  // B × T × 60 → B × T × 144 through the script module or the network.
  torch::Tensor forward(const torch::Tensor& x);
};

// Rows × cols float tensor ↔ ModelMatrix (copies).
torch::Tensor to_tensor(const ModelMatrix& m);
ModelMatrix to_matrix(const torch::Tensor& t);

}  // namespace imuposer
