#include "imuposer/model/pose_model.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <sstream>

#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/option_error.h"
#include "imuposer/core/text_file.h"
#include "pose_network.h"

namespace imuposer {

namespace {
const std::string kTranslationPrefix = "translation.";

// The metadata's `input_heading` (absent: as-recorded; "random" is a training mode, not an input
// framing). InputError "WHAT: input_heading ..." otherwise.
template <class Json>
HeadingMode input_heading_of(const Json& meta, const std::string& what) {
  if (!meta.contains("input_heading")) return HeadingMode::as_recorded;
  const auto& v = meta["input_heading"];
  const std::string name = v.is_string() ? v.template get<std::string>() : v.dump();
  if (name == heading_mode_name(HeadingMode::calibrated)) return HeadingMode::calibrated;
  if (name == heading_mode_name(HeadingMode::as_recorded)) return HeadingMode::as_recorded;
  throw InputError(what + ": input_heading must be \"calibrated\" or \"as-recorded\", not " + name);
}
}  // namespace

PoseNetworkImpl::PoseNetworkImpl(int hidden, int layers, double p, int outputs, bool bidirectional) {
  dropout = register_module("dropout", torch::nn::Dropout(torch::nn::DropoutOptions(p)));
  linear1 = register_module("linear1", torch::nn::Linear(kModelInputWidth, hidden));
  rnn = register_module(
      "rnn",
      torch::nn::LSTM(
          torch::nn::LSTMOptions(hidden, hidden).num_layers(layers).bidirectional(bidirectional).batch_first(true)));
  linear2 = register_module("linear2", torch::nn::Linear((bidirectional ? 2 : 1) * hidden, outputs));
}

torch::Tensor PoseNetworkImpl::forward(const torch::Tensor& x) {
  return linear2(std::get<0>(rnn(torch::relu(linear1(dropout(x))))));
}

torch::Tensor PoseModel::Impl::forward(const torch::Tensor& x) {
  if (!script) return network->forward(x);
  c10::IValue out = script->forward({x});
  if (out.isTuple()) out = out.toTupleRef().elements().at(0);
  return out.toTensor();
}

torch::Tensor to_tensor(const ModelMatrix& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), m.cols()}, torch::kFloat32).clone();
}

ModelMatrix to_matrix(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat32).contiguous();
  ModelMatrix m(c.size(0), c.size(1));
  std::memcpy(m.data(), c.data_ptr<float>(), sizeof(float) * static_cast<std::size_t>(m.size()));
  return m;
}

PoseModel::PoseModel(const ModelArchitecture& a, unsigned long long seed) : impl_(std::make_shared<Impl>()) {
  if (a.hidden < 1 || a.hidden > 4096)
    throw InputError("hidden size must be 1–4096 (got " + std::to_string(a.hidden) + ")");
  if (a.layers < 1 || a.layers > 8) throw InputError("layers must be 1–8");
  torch::manual_seed(seed);
  impl_->architecture = a;
  impl_->network = PoseNetwork(a.hidden, a.layers, a.dropout);
  impl_->network->eval();
}

const ModelArchitecture& PoseModel::architecture() const {
  return impl_->architecture;
}
const std::string& PoseModel::metadata_json() const {
  return impl_->metadata;
}
HeadingMode PoseModel::input_heading() const {
  return impl_->input_heading;
}
double PoseModel::acc_scale() const {
  return impl_->acc_scale;
}

long PoseModel::parameter_count() const {
  long n = 0;
  if (impl_->script)
    for (const auto& p : impl_->script->parameters()) n += p.numel();
  else
    for (const auto& p : impl_->network->parameters()) n += p.numel();
  return n;
}

bool PoseModel::is_torchscript() const {
  return impl_->script.has_value();
}

NpzArchive PoseModel::weights() const {
  if (!impl_->weights_known)
    throw InputError(
        "this TorchScript module's parameters do not carry the official names (linear1.weight, rnn.weight_ih_l0, …); "
        "only its own forward can run it");
  NpzArchive a;
  auto add = [&a](const PoseNetwork& net, const std::string& prefix) {
    for (const auto& item : net->named_parameters()) {
      const torch::Tensor t = item.value().detach().contiguous().to(torch::kFloat32);
      std::vector<std::int64_t> shape(t.sizes().begin(), t.sizes().end());
      a[prefix + item.key()] = NpyArray::from_floats(
          std::span<const float>(t.data_ptr<float>(), static_cast<std::size_t>(t.numel())), shape);
    }
  };
  add(impl_->network, "");
  if (impl_->translation) add(impl_->translation, kTranslationPrefix);
  return a;
}

bool PoseModel::has_translation() const {
  return static_cast<bool>(impl_->translation);
}
const TranslationArchitecture& PoseModel::translation_architecture() const {
  return impl_->translation_architecture;
}

void PoseModel::add_translation(const TranslationArchitecture& a, unsigned long long seed) {
  if (a.hidden < 1 || a.hidden > 4096)
    throw InputError("translation hidden size must be 1–4096 (got " + std::to_string(a.hidden) + ")");
  if (a.layers < 1 || a.layers > 8)
    throw InputError("translation layers must be 1–8 (got " + std::to_string(a.layers) + ")");
  torch::manual_seed(seed);
  impl_->translation = PoseNetwork(a.hidden, a.layers, 0.0, kRootOutputWidth, false);
  impl_->translation->eval();
  impl_->translation_architecture = a;
}

ModelMatrix PoseModel::predict_root(const ModelMatrix& input) const {
  if (!impl_->translation)
    throw InputError("this model has no root-motion network (train one with train --translation)");
  check_model_input(input, "predict");
  if (input.rows() == 0) return ModelMatrix(0, kRootOutputWidth);
  torch::NoGradGuard no_grad;
  impl_->translation->eval();
  torch::Tensor y = impl_->translation->forward(to_tensor(input).unsqueeze(0)).squeeze(0);
  y = torch::cat({torch::sigmoid(y.narrow(1, 0, 2)), y.narrow(1, 2, 3)}, 1);
  return to_matrix(y);
}

void PoseModel::save(const std::string& path, const std::string& metadata_json) const {
  nlohmann::ordered_json meta;
  try {
    meta = nlohmann::ordered_json::parse(metadata_json);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("PoseModel::save: metadata is not JSON: ") + e.what());
  }
  meta["format"] = "imuposer-pose-model";
  meta["version"] = 1;
  meta["architecture"] = {{"type", "bilstm"},
                          {"input", kModelInputWidth},
                          {"hidden", impl_->architecture.hidden},
                          {"layers", impl_->architecture.layers},
                          {"bidirectional", true},
                          {"output", kModelOutputWidth},
                          {"dropout", impl_->architecture.dropout},
                          {"parameters", parameter_count()}};
  meta["input_layout"] = {{"locations", {"lw", "rw", "lp", "rp", "h"}},
                          {"order", "acc (5 x 3, m/s^2 / acc_scale, world) then ori (5 x 9, row-major, sensor->world)"},
                          {"absent", "zeros"}};
  meta["output_layout"] = "24 SMPL joints x 6D local rotation (first two matrix columns)";
  if (impl_->translation) {
    long n = 0;
    for (const auto& p : impl_->translation->parameters()) n += p.numel();
    nlohmann::ordered_json t = meta.contains("translation") && meta["translation"].is_object()
                                   ? meta["translation"]
                                   : nlohmann::ordered_json::object();
    t["architecture"] = {{"type", "lstm"},
                         {"input", kModelInputWidth},
                         {"hidden", impl_->translation_architecture.hidden},
                         {"layers", impl_->translation_architecture.layers},
                         {"bidirectional", false},
                         {"output", kRootOutputWidth},
                         {"parameters", n}};
    t["weights_prefix"] = kTranslationPrefix;
    t["output_layout"] =
        "contact logits (left, right ball of the foot; sigmoid: probability), root velocity x, y, z (m/s, the "
        "pelvis's heading frame)";
    meta["translation"] = t;
  } else {
    meta.erase("translation");
  }
  meta["acc_scale"] = impl_->acc_scale;
  meta["fps"] = kModelFps;
  meta["window_frames"] = kModelWindowFrames;
  NpzArchive a = weights();
  const std::string text = meta.dump(2);
  a["meta"] = NpyArray::from_bytes(
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
      {static_cast<std::int64_t>(text.size())});
  const HeadingMode heading = input_heading_of(meta, "PoseModel::save");
  write_npz(path, a);
  impl_->metadata = text;
  impl_->input_heading = heading;
}

bool is_torchscript_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".pt" || ext == ".pth" || ext == ".ts" || ext == ".torchscript";
}

namespace {

std::string shape_text(c10::IntArrayRef sizes) {
  std::string s;
  for (auto d : sizes) s += (s.empty() ? "" : ", ") + std::to_string(d);
  return "(" + s + ")";
}

// A TorchScript module: loaded, checked on a 1 × 3 × 60 probe, and its official-named parameters
// (under their common prefix) copied into the network when all are there with the right shapes.
PoseModel load_torchscript(const std::string& path, std::shared_ptr<PoseModel::Impl> impl) {
  torch::jit::Module m;
  try {
    m = torch::jit::load(path);
  } catch (const c10::Error& e) {
    throw InputError(path +
                     ": not a TorchScript module (write one with torch.jit.trace(…).save(); a torch.save() state dict "
                     "cannot be read)");
  }
  m.eval();
  torch::NoGradGuard no_grad;
  impl->script = m;
  torch::Tensor y;
  try {
    y = impl->forward(torch::zeros({1, 3, kModelInputWidth}));
  } catch (const std::exception& e) {
    // The interpreter's message ends with the error itself (after the TorchScript traceback).
    std::string why = e.what(), line;
    std::istringstream lines(why);
    for (std::string l; std::getline(lines, l);)
      if (l.find_first_not_of(" \t") != std::string::npos) line = l.substr(l.find_first_not_of(" \t"));
    throw InputError(path + ": forward(x) with x of shape (1, 3, 60) failed: " + line);
  }
  if (y.dim() != 3 || y.size(0) != 1 || y.size(1) != 3 || y.size(2) != kModelOutputWidth)
    throw InputError(path + ": forward(x) with x of shape (1, 3, 60) gave " + shape_text(y.sizes()) +
                     "; the pose model gives (1, 3, 144)");
  std::map<std::string, torch::Tensor> params;
  for (const auto& p : m.named_parameters(true)) params[p.name] = p.value;
  std::string prefix;
  bool found = false;
  for (const auto& [name, t] : params) {
    const std::string key = "linear1.weight";
    if (name.size() >= key.size() && name.compare(name.size() - key.size(), key.size(), key) == 0 && t.dim() == 2) {
      prefix = name.substr(0, name.size() - key.size());
      found = true;
      break;
    }
  }
  nlohmann::ordered_json meta;
  meta["format"] = "torchscript";
  meta["source"] = path;
  impl->weights_known = false;
  impl->architecture = {0, 0, 0.0};
  if (found) {
    ModelArchitecture a{static_cast<int>(params[prefix + "linear1.weight"].size(0)), 0, 0.2};
    while (params.count(prefix + "rnn.weight_ih_l" + std::to_string(a.layers))) ++a.layers;
    if (a.layers > 0 && a.hidden > 0 && a.hidden <= 4096 && a.layers <= 8) {
      torch::manual_seed(0);
      PoseNetwork net(a.hidden, a.layers, a.dropout);
      bool all = true;
      for (auto& item : net->named_parameters()) {
        const auto it = params.find(prefix + item.key());
        if (it == params.end() || it->second.sizes() != item.value().sizes()) {
          all = false;
          break;
        }
        item.value().copy_(it->second.to(torch::kFloat32));
      }
      if (all) {
        net->eval();
        impl->network = net;
        impl->architecture = a;
        impl->weights_known = true;
        meta["architecture"] = {{"type", "bilstm"},
                                {"input", kModelInputWidth},
                                {"hidden", a.hidden},
                                {"layers", a.layers},
                                {"output", kModelOutputWidth}};
        meta["parameter_prefix"] = prefix;
      }
    }
  }
  impl->metadata = meta.dump(2);
  return PoseModel::from_impl(std::move(impl));
}

}  // namespace

PoseModel PoseModel::load(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such model file");
  require_regular_file(path, "model file");
  if (is_torchscript_path(path)) {
    auto impl = std::make_shared<Impl>();
    return load_torchscript(path, impl);
  }
  return from_archive(read_npz(path), path);
}

void PoseModel::save_torchscript(const std::string& path) const {
  const NpzArchive w = weights();  // refuses modules without the official names
  const ModelArchitecture& a = impl_->architecture;
  torch::NoGradGuard no_grad;
  auto param = [&](torch::jit::Module& m, const std::string& key, const std::string& name) {
    const NpyArray& arr = w.at(key);
    const std::vector<double> v = arr.to_doubles();
    std::vector<float> f(v.begin(), v.end());
    m.register_parameter(name, torch::from_blob(f.data(), arr.shape, torch::kFloat32).clone(), false);
  };
  torch::jit::Module linear1("__torch__.imuposer.Linear1"), linear2("__torch__.imuposer.Linear2"),
      rnn("__torch__.imuposer.LSTM"), net("__torch__.imuposer.RNN"), root("__torch__.imuposer.Export");
  for (const char* n : {"weight", "bias"}) {
    param(linear1, std::string("linear1.") + n, n);
    param(linear2, std::string("linear2.") + n, n);
  }
  std::string flat;
  for (int l = 0; l < a.layers; ++l)
    for (const char* dir : {"", "_reverse"})
      for (const char* n : {"weight_ih", "weight_hh", "bias_ih", "bias_hh"}) {
        const std::string name = std::string(n) + "_l" + std::to_string(l) + dir;
        param(rnn, "rnn." + name, name);
        flat += (flat.empty() ? "" : ", ") + std::string("self.rnn.") + name;
      }
  net.register_module("linear1", linear1);
  net.register_module("rnn", rnn);
  net.register_module("linear2", linear2);
  std::ostringstream src;
  src << "def forward(self, x):\n"
      << "    h = torch.relu(torch.linear(x, self.linear1.weight, self.linear1.bias))\n"
      << "    h0 = torch.zeros([" << 2 * a.layers << ", x.size(0), " << a.hidden << "], dtype=x.dtype)\n"
      << "    y = torch.lstm(h, [h0, h0], [" << flat << "], True, " << a.layers << ", 0.0, False, True, True)\n"
      << "    return torch.linear(y[0], self.linear2.weight, self.linear2.bias)\n";
  net.define(src.str());
  root.register_module("net", net);
  root.define("def forward(self, x):\n    return self.net.forward(x)\n");
  // Serialized in memory, then written by write_text_file (checked, atomic): libtorch's file writer
  // throws from a destructor when a write fails, which aborted the process on a full disk.
  std::ostringstream bytes;
  try {
    root.save(bytes);
  } catch (const c10::Error&) {
    throw InputError(path + ": cannot serialize the TorchScript module");
  }
  write_text_file(path, std::move(bytes).str());
}

PoseModel PoseModel::load_default() {
  const std::span<const std::uint8_t> bytes = embedded_default_model_bytes();
  if (bytes.empty())
    throw OptionError("model",
                      "this build has no shipped model (assets/models/imuposer_default.npz): name a model file (\x1f)");
  return from_archive(read_npz_bytes(bytes, "the shipped model"), "the shipped model");
}

PoseModel PoseModel::load_or_default(const std::string& path) {
  return path.empty() ? load_default() : load(path);
}

PoseModel PoseModel::from_archive(const NpzArchive& a, const std::string& path) {
  const NpyArray& meta_bytes = npz_get(a, "meta", path);
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(std::string(meta_bytes.bytes.begin(), meta_bytes.bytes.end()));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ":meta: not valid JSON (" + std::string(e.what()) + ")");
  }
  auto need = [&](const nlohmann::json& j, const std::string& key, const std::string& where) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) throw InputError(path + ":meta: missing key '" + where + key + "'");
    return j[key];
  };
  const auto& arch = need(meta, "architecture", "");
  ModelArchitecture a_;
  try {
    a_.hidden = need(arch, "hidden", "architecture.").get<int>();
    a_.layers = need(arch, "layers", "architecture.").get<int>();
    a_.dropout = arch.value("dropout", 0.2);
    if (need(arch, "input", "architecture.").get<int>() != kModelInputWidth ||
        need(arch, "output", "architecture.").get<int>() != kModelOutputWidth)
      throw InputError(path + ":meta: architecture input/output must be " + std::to_string(kModelInputWidth) + "/" +
                       std::to_string(kModelOutputWidth));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ":meta: architecture: " + std::string(e.what()));
  }
  const double acc_scale = need(meta, "acc_scale", "").get<double>();
  need(meta, "fps", "");
  need(meta, "window_frames", "");
  PoseModel model(a_, 0);
  model.impl_->acc_scale = acc_scale;
  torch::NoGradGuard no_grad;
  if (meta.contains("translation")) {
    TranslationArchitecture t;
    try {
      const auto& ta = need(meta["translation"], "architecture", "translation.");
      t.hidden = need(ta, "hidden", "translation.architecture.").get<int>();
      t.layers = need(ta, "layers", "translation.architecture.").get<int>();
      if (need(ta, "output", "translation.architecture.").get<int>() != kRootOutputWidth)
        throw InputError(path + ":meta: translation.architecture.output must be " + std::to_string(kRootOutputWidth));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path + ":meta: translation: " + std::string(e.what()));
    }
    try {
      model.add_translation(t, 0);
    } catch (const InputError& e) {
      throw InputError(path + ":meta: " + e.what());
    }
  }
  auto fill = [&](PoseNetwork& net, const std::string& prefix) {
    for (auto& item : net->named_parameters()) {
      const std::string key = prefix + item.key();
      const NpyArray& w = npz_get(a, key, path);
      const std::vector<std::int64_t> want(item.value().sizes().begin(), item.value().sizes().end());
      if (w.shape != want) {
        std::string ws, hs;
        for (auto d : want) ws += (ws.empty() ? "" : ", ") + std::to_string(d);
        for (auto d : w.shape) hs += (hs.empty() ? "" : ", ") + std::to_string(d);
        throw InputError(path + ":" + key + ": shape (" + hs + "), the architecture needs (" + ws + ")");
      }
      const std::vector<double> v = w.to_doubles();
      std::vector<float> f(v.begin(), v.end());
      item.value().copy_(torch::from_blob(f.data(), item.value().sizes(), torch::kFloat32));
    }
  };
  fill(model.impl_->network, "");
  if (model.impl_->translation) fill(model.impl_->translation, kTranslationPrefix);
  model.impl_->input_heading = input_heading_of(meta, path + ":meta");
  model.impl_->metadata = meta.dump(2);
  return model;
}

ModelMatrix PoseModel::predict_offline(const ModelMatrix& input) const {
  check_model_input(input, "predict");
  if (input.rows() == 0) return ModelMatrix(0, kModelOutputWidth);
  torch::NoGradGuard no_grad;
  if (!impl_->script) impl_->network->eval();
  const torch::Tensor x = to_tensor(input).unsqueeze(0);
  return to_matrix(impl_->forward(x).squeeze(0));
}

ModelMatrix PoseModel::predict_online(const ModelMatrix& input, int batch) const {
  check_model_input(input, "predict");
  const Eigen::Index n = input.rows();
  ModelMatrix out(n, kModelOutputWidth);
  if (n == 0) return out;
  torch::NoGradGuard no_grad;
  if (!impl_->script) impl_->network->eval();
  const torch::Tensor all = to_tensor(input);
  // The first frames' windows are shorter than a full one: each runs alone (equal lengths in a batch
  // need no packed sequences, which are slow in libtorch's CPU LSTM).
  const Eigen::Index full_from = std::min<Eigen::Index>(n, kModelWindowFrames - 1);
  for (Eigen::Index t = 0; t < full_from; ++t) {
    const torch::Tensor y = impl_->forward(all.narrow(0, 0, t + 1).unsqueeze(0));
    const torch::Tensor last = y[0][t].contiguous();
    std::memcpy(out.row(t).data(), last.data_ptr<float>(), sizeof(float) * kModelOutputWidth);
  }
  batch = std::max(1, batch);
  for (Eigen::Index first = full_from; first < n; first += batch) {
    const Eigen::Index count = std::min<Eigen::Index>(batch, n - first);
    std::vector<torch::Tensor> windows;
    for (Eigen::Index k = 0; k < count; ++k)
      windows.push_back(all.narrow(0, first + k + 1 - kModelWindowFrames, kModelWindowFrames));
    const torch::Tensor y = impl_->forward(torch::stack(windows));
    const torch::Tensor last = y.select(1, kModelWindowFrames - 1).contiguous();
    std::memcpy(out.row(first).data(), last.data_ptr<float>(),
                sizeof(float) * kModelOutputWidth * static_cast<std::size_t>(count));
  }
  return out;
}

}  // namespace imuposer
