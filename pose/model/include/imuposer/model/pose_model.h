// The IMUPoser pose network and its model file. Network, exactly as the paper and the official code:
// dropout 0.2 on the input → Linear(60 → H) + ReLU → 2-layer bidirectional LSTM (hidden H) →
// Linear(2H → 144). libtorch (CPU) runs it; its headers stay out of this one.
//
// Model file (.npz): the weights under PyTorch's state-dict names of the official `RNN` module
// (`linear1.weight` (H, 60), `linear1.bias`, `rnn.weight_ih_l0` (4H, H), `rnn.weight_hh_l0`,
// `rnn.bias_ih_l0`, `rnn.bias_hh_l0`, the same with `_reverse`, layer 1 with input 2H, `linear2.weight`
// (144, 2H), `linear2.bias`; float32) and `meta` (uint8 JSON: see docs/pose-model.md — architecture,
// input layout, acc_scale, fps, window, training data and licence, evaluation results).
//
// Root motion (issue 31, optional): a second, causal network on the same input — Linear(60 → Ht) + ReLU →
// Ht-unit unidirectional LSTM (`layers`) → Linear(Ht → 5): the two contact logits and the root velocity
// (model_input.h's root layout; the contacts pass through a sigmoid in predict_root). Causal, so a frame's
// output depends on the frames up to it only: offline and online are the same pass, and the live mode steps
// it one frame at a time. Its weights sit in the same file under "translation." (`translation.linear1.weight`
// (Ht, 60), `translation.rnn.weight_ih_l0` (4Ht, Ht), …, `translation.linear2.weight` (5, Ht)) and the
// metadata's `translation` object (its architecture, output layout, and the labels' thresholds) says it is
// there; files without it load as pose-only models. The pose network does not see it: fine-tuning it in
// (train --translation) leaves the pose weights bit for bit as they were.
//
// TorchScript: `load` also takes a TorchScript module (.pt, .pth, .ts, .torchscript; e.g. the official
// PyTorch model exported with torch.jit.trace, docs/pose-model.md) whose forward maps B × T × 60 to
// B × T × 144 (or a tuple whose first element does). That module runs inference as it is; when its
// parameters carry the official names (under any common prefix, e.g. "net.linear1.weight") their
// values are also taken over, so the Eigen path, refinement and `save` work on it.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "imuposer/core/npz.h"
#include "imuposer/motion/heading.h"
#include "imuposer/scoring/model_input.h"

namespace imuposer {

struct ModelArchitecture {
  int hidden = 512;  // H (the paper's 512: 10.7 M parameters)
  int layers = 2;
  double dropout = 0.2;
};

struct TranslationArchitecture {
  int hidden = 64;
  int layers = 2;
};

// The embedded shipped model file's bytes (empty when the build has none).
std::span<const std::uint8_t> embedded_default_model_bytes();

// Whether `path` names a TorchScript module by its extension: .pt, .pth, .ts or .torchscript (any case).
bool is_torchscript_path(const std::string& path);

class PoseModel {
 public:
  // A fresh network, initialized as PyTorch does, from `seed`.
  PoseModel(const ModelArchitecture& architecture, unsigned long long seed);
  // A model file (.npz, as above). Throws InputError naming the file for a missing metadata key,
  // a missing weight, or a weight of the wrong shape.
  static PoseModel load(const std::string& path);
  // The shipped model (assets/models/imuposer_default.npz, embedded at build time); InputError when
  // the build has none. `load_or_default("")` is the shipped one.
  static PoseModel load_default();
  static PoseModel load_or_default(const std::string& path);
  static PoseModel from_archive(const NpzArchive& archive, const std::string& what);
  // Writes the network as a TorchScript module (a module `Export` with the official `RNN` as its
  // submodule `net`, as docs/pose-model.md's export makes), loadable here and by torch.jit.load.
  void save_torchscript(const std::string& path) const;
  // Writes the model file atomically, with `metadata_json` (an object; architecture, input layout,
  // acc_scale, fps and window are filled in).
  void save(const std::string& path, const std::string& metadata_json = "{}") const;

  const ModelArchitecture& architecture() const;
  const std::string& metadata_json() const;  // as loaded or last saved
  // How the model's input must be framed (metadata `input_heading`; absent: as-recorded): a
  // calibrated model was trained on motions facing +Z at their start (heading.h).
  HeadingMode input_heading() const;
  double acc_scale() const;
  long parameter_count() const;

  // Offline: the whole sequence in one pass (frames × 60 → frames × 144).
  ModelMatrix predict_offline(const ModelMatrix& input) const;
  // Online: frame t's output is the last frame of the network run on the window of the
  // kModelWindowFrames frames ending at t (fewer at the start) — what a live system can compute.
  // Windows are batched `batch` at a time.
  ModelMatrix predict_online(const ModelMatrix& input, int batch = 64) const;

  // Root motion (above): whether the model has it, and frames × 60 → frames × 5 (contact probabilities,
  // heading-frame root velocity m/s), one causal pass. InputError when the model has none.
  bool has_translation() const;
  const TranslationArchitecture& translation_architecture() const;
  ModelMatrix predict_root(const ModelMatrix& input) const;
  // Gives the model a fresh root-motion network, initialized as PyTorch does from `seed` (replacing any).
  void add_translation(const TranslationArchitecture& architecture, unsigned long long seed);

  // The weights as float32 arrays under their state-dict names (the root-motion network's under "translation.").
  // InputError for a TorchScript module whose parameters do not carry the official names.
  NpzArchive weights() const;
  bool is_torchscript() const;

  struct Impl;
  Impl& impl() const { return *impl_; }
  static PoseModel from_impl(std::shared_ptr<Impl> impl) { return PoseModel(std::move(impl)); }

 private:
  explicit PoseModel(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace imuposer
