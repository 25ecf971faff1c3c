#include "imuposer/model/eigen_pose_network.h"

#include <atomic>
#include <cmath>
#include <thread>

#include "imuposer/core/error.h"
#include "imuposer/model/eigen_root_network.h"
#include "lstm_step.h"

namespace imuposer {
namespace {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Matrix weight(const NpzArchive& a, const std::string& key, Eigen::Index rows, Eigen::Index cols) {
  const NpyArray& w = npz_get(a, key, "model");
  const std::vector<double> v = w.to_doubles();
  if (static_cast<Eigen::Index>(v.size()) != rows * cols) throw InputError("model:" + key + ": unexpected size");
  Matrix m(rows, cols);
  for (Eigen::Index k = 0; k < rows * cols; ++k) m.data()[k] = static_cast<float>(v[static_cast<std::size_t>(k)]);
  return m;
}

Eigen::VectorXf vector(const NpzArchive& a, const std::string& key, Eigen::Index n) {
  const Matrix m = weight(a, key, n, 1);
  return Eigen::Map<const Eigen::VectorXf>(m.data(), n);
}

// Two threads meeting after every recurrent step (each has written its units of h(t), which both
// read at t + 1). Spins briefly — a step takes tens of µs — then sleeps on the counter.
class StepBarrier {
 public:
  void arrive_and_wait(int me, int step) {
    arrived_[me].store(step + 1, std::memory_order_release);
    arrived_[me].notify_one();
    std::atomic<int>& other = arrived_[1 - me];
    for (int spin = 0;; ++spin) {
      const int seen = other.load(std::memory_order_acquire);
      if (seen > step) return;
      if (spin > 4000) other.wait(seen, std::memory_order_acquire);
    }
  }

 private:
  std::atomic<int> arrived_[2] = {0, 0};
};

}  // namespace

struct EigenPoseNetwork::Direction {
  lstm::PackedGates w_ih, w_hh;
  std::vector<float> bias;  // b_ih + b_hh (4H)
};

EigenPoseNetwork::EigenPoseNetwork(const PoseModel& model, const std::string& kernel, int threads, Recurrent recurrent)
    : kernels_(&lstm::kernels(kernel)), two_threads_(threads >= 2) {
  const NpzArchive a = model.weights();
  hidden_ = model.architecture().hidden;
  layers_ = model.architecture().layers;
  const Eigen::Index H = hidden_;
  w1_ = weight(a, "linear1.weight", H, kModelInputWidth);
  b1_ = vector(a, "linear1.bias", H);
  for (int l = 0; l < layers_; ++l) {
    const int in = l == 0 ? hidden_ : 2 * hidden_;
    for (const bool reverse : {false, true}) {
      const std::string suffix = "_l" + std::to_string(l) + (reverse ? "_reverse" : "");
      auto d = std::make_shared<Direction>();
      d->w_ih = lstm::pack_gates(weight(a, "rnn.weight_ih" + suffix, 4 * H, in).data(), hidden_, in);
      d->w_hh = lstm::pack_gates(weight(a, "rnn.weight_hh" + suffix, 4 * H, H).data(), hidden_, hidden_);
      if (recurrent == Recurrent::fp16) d->w_hh = lstm::to_half(std::move(d->w_hh));
      const Eigen::VectorXf bias = vector(a, "rnn.bias_ih" + suffix, 4 * H) + vector(a, "rnn.bias_hh" + suffix, 4 * H);
      d->bias.assign(bias.data(), bias.data() + bias.size());
      (reverse ? backward_ : forward_).push_back(std::move(d));
    }
  }
  w2_ = weight(a, "linear2.weight", kModelOutputWidth, 2 * H);
  b2_ = vector(a, "linear2.bias", kModelOutputWidth);
}

EigenPoseNetwork::~EigenPoseNetwork() = default;

const char* EigenPoseNetwork::kernel_name() const {
  return kernels_->name;
}

std::vector<std::string> EigenPoseNetwork::available_kernels() {
  return lstm::available_kernels();
}

Matrix EigenPoseNetwork::run(const Direction& d, const Matrix& x, bool reverse, bool two_threads, const Matrix* given,
                             Eigen::Index given_first) const {
  const int T = static_cast<int>(given ? given->rows() : x.rows()), H = hidden_, panels = d.w_hh.panels;
  Matrix projected(given ? 0 : T, 4 * H), h_out(T, H);
  // Frame t's gate row: given gates are a ring whose frame 0 is row given_first.
  const auto gate_row = [&](int t) {
    return given ? given->row((given_first + t) % T).data() : projected.row(t).data();
  };
  std::vector<float> c(static_cast<std::size_t>(H), 0.0f);
  const std::vector<float> zeros(static_cast<std::size_t>(H), 0.0f);
  StepBarrier barrier;
  const auto step = d.w_hh.half.empty() ? kernels_->step : kernels_->step_half;
  // Panels [begin, end): their gate rows of every frame, then their units of every step.
  const auto work = [&](int begin, int end, int me) {
    if (!given)
      kernels_->project(d.w_ih, d.bias.data(), x.data(), static_cast<int>(x.cols()), T, projected.data(), begin, end);
    for (int s = 0; s < T; ++s) {
      const int t = reverse ? T - 1 - s : s;
      const float* prev = s == 0 ? zeros.data() : h_out.row(reverse ? t + 1 : t - 1).data();
      step(d.w_hh, gate_row(t), prev, h_out.row(t).data(), c.data(), begin, end);
      if (me >= 0) barrier.arrive_and_wait(me, s);
    }
  };
  if (!two_threads || panels < 2) {
    work(0, panels, -1);
  } else {
    const int mid = panels / 2;
    std::thread other([&] { work(mid, panels, 1); });
    work(0, mid, 0);
    other.join();
  }
  return h_out;
}

Matrix EigenPoseNetwork::first_layer_input(const ModelMatrix& input) const {
  Matrix x = input * w1_.transpose();
  x.rowwise() += b1_.transpose();
  return x.cwiseMax(0.0f);
}

Matrix EigenPoseNetwork::both_directions(int layer, const Matrix& x, const Matrix* gates, Eigen::Index first) const {
  Matrix f, b;
  const Matrix* gf = gates ? &gates[0] : nullptr;
  const Matrix* gb = gates ? &gates[1] : nullptr;
  if (!two_threads_) {
    f = run(*forward_[layer], x, false, false, gf, first);
    b = run(*backward_[layer], x, true, false, gb, first);
  } else {
    std::thread other([&] { b = run(*backward_[layer], x, true, false, gb, first); });
    f = run(*forward_[layer], x, false, false, gf, first);
    other.join();
  }
  Matrix next(f.rows(), 2 * hidden_);
  next << f, b;
  return next;
}

ModelMatrix EigenPoseNetwork::forward(const ModelMatrix& input) const {
  check_model_input(input, "predict");
  Matrix x = first_layer_input(input);
  for (int l = 0; l < layers_; ++l) x = both_directions(l, x);
  Matrix y = x * w2_.transpose();
  y.rowwise() += b2_.transpose();
  return y;
}

void EigenPoseNetwork::first_layer_gates(const ModelMatrix& window, SlidingWindowCache& cache) const {
  if (cache.network != this || cache.gates[0].cols() != 4 * hidden_) {  // filled by another network, or never
    cache.window.resize(0, 0);
    cache.network = this;
  }
  const Eigen::Index n = window.rows(), m = cache.window.rows();
  enum { none, same, slid, grown } reuse = none;
  if (cache.window.cols() == window.cols() && m > 0) {
    if (m == n && window == cache.window)
      reuse = same;
    else if (m == n && window.topRows(n - 1) == cache.window.bottomRows(n - 1))
      reuse = slid;
    else if (m == n - 1 && window.topRows(m) == cache.window)
      reuse = grown;  // the first 125 ticks
  }
  cache.window.resize(0, 0);                 // until the gates are whole again (an allocation may throw below)
  if (reuse == grown && cache.first != 0) {  // a ring grows only in frame order
    for (Matrix& g : cache.gates) {
      const Matrix ordered = (Matrix(m, g.cols()) << g.bottomRows(m - cache.first), g.topRows(cache.first)).finished();
      g = ordered;
    }
    cache.first = 0;
  }
  const Eigen::Index kept = reuse == none ? 0 : reuse == same ? n : n - 1;  // frames whose gates are held
  // Where the new frames' gates go: the oldest frame's row when slid (the ring turns by one), else
  // after the held ones.
  const Eigen::Index row = reuse == slid ? cache.first : kept;
  if (reuse == none) cache.first = 0;
  if (reuse == slid) cache.first = (cache.first + 1) % n;
  const Matrix x = kept < n ? first_layer_input(window.bottomRows(n - kept)) : Matrix();
  for (int k = 0; k < 2; ++k) {
    const Direction& d = k == 0 ? *forward_[0] : *backward_[0];
    Matrix& g = cache.gates[k];
    if (reuse == none) g.resize(n, 4 * hidden_);
    if (reuse == grown) g.conservativeResize(n, Eigen::NoChange);
    if (kept < n)
      kernels_->project(d.w_ih, d.bias.data(), x.data(), static_cast<int>(x.cols()), static_cast<int>(n - kept),
                        g.row(row).data(), 0, d.w_ih.panels);
  }
  cache.window = window;
  cache.reused_rows += kept;
}

Eigen::VectorXf EigenPoseNetwork::last_frame(const ModelMatrix& window, SlidingWindowCache* cache) const {
  check_model_input(window, "predict");
  if (window.rows() == 0 || window.rows() > kModelWindowFrames)
    throw InputError("an online window has 1 to 125 frames");
  Matrix x;
  int l = 0;
  if (cache && layers_ > 1) {  // the first layer from the cached gates: its input is needed for new frames only
    first_layer_gates(window, *cache);
    x = both_directions(0, Matrix(), cache->gates, cache->first);
    l = 1;
  } else {
    x = first_layer_input(window);
  }
  for (; l + 1 < layers_; ++l) x = both_directions(l, x);
  // Last layer: for the last frame the backward direction has seen that frame alone (one cell from a
  // zero state); the forward direction runs over the window, its panels split between two threads.
  l = layers_ - 1;
  const Matrix x_last = x.bottomRows(1);
  const Matrix b_last = run(*backward_[l], x_last, true, false);
  const Matrix f_last = run(*forward_[l], x, false, two_threads_).bottomRows(1);
  Eigen::VectorXf last(2 * hidden_);
  last << f_last.transpose(), b_last.transpose();
  return w2_ * last + b2_;
}

struct EigenRootNetwork::Weights {
  const lstm::Kernels* kernels = &lstm::kernels();
  int hidden = 0;
  Matrix w1;  // H × 60
  Eigen::VectorXf b1;
  std::vector<lstm::PackedGates> w_ih, w_hh;  // per layer
  std::vector<std::vector<float>> bias;       // b_ih + b_hh (4H) per layer
  Matrix w2;                                  // 5 × H
  Eigen::VectorXf b2;
};

EigenRootNetwork::EigenRootNetwork(const PoseModel& model) : w_(std::make_unique<Weights>()) {
  if (!model.has_translation())
    throw InputError("this model has no root-motion network (train one with train --translation)");
  const NpzArchive a = model.weights();
  const int H = model.translation_architecture().hidden, layers = model.translation_architecture().layers;
  w_->hidden = H;
  w_->w1 = weight(a, "translation.linear1.weight", H, kModelInputWidth);
  w_->b1 = vector(a, "translation.linear1.bias", H);
  for (int l = 0; l < layers; ++l) {
    const std::string suffix = "_l" + std::to_string(l);
    w_->w_ih.push_back(lstm::pack_gates(weight(a, "translation.rnn.weight_ih" + suffix, 4 * H, H).data(), H, H));
    w_->w_hh.push_back(lstm::pack_gates(weight(a, "translation.rnn.weight_hh" + suffix, 4 * H, H).data(), H, H));
    const Eigen::VectorXf bias =
        vector(a, "translation.rnn.bias_ih" + suffix, 4 * H) + vector(a, "translation.rnn.bias_hh" + suffix, 4 * H);
    w_->bias.emplace_back(bias.data(), bias.data() + bias.size());
  }
  w_->w2 = weight(a, "translation.linear2.weight", kRootOutputWidth, H);
  w_->b2 = vector(a, "translation.linear2.bias", kRootOutputWidth);
  reset();
}

EigenRootNetwork::~EigenRootNetwork() = default;

void EigenRootNetwork::reset() {
  const auto H = static_cast<std::size_t>(w_->hidden);
  h_.assign(w_->w_ih.size(), std::vector<float>(H, 0.0f));
  c_.assign(w_->w_ih.size(), std::vector<float>(H, 0.0f));
}

std::array<float, kRootOutputWidth> EigenRootNetwork::step(const float* input) {
  const int H = w_->hidden;
  const Eigen::Map<const Eigen::VectorXf> x(input, kModelInputWidth);
  Eigen::VectorXf layer_in = (w_->w1 * x + w_->b1).cwiseMax(0.0f);
  std::vector<float> gates(static_cast<std::size_t>(4 * H)), next(static_cast<std::size_t>(H));
  for (std::size_t l = 0; l < w_->w_ih.size(); ++l) {
    const int panels = w_->w_hh[l].panels;
    w_->kernels->project(w_->w_ih[l], w_->bias[l].data(), layer_in.data(), H, 1, gates.data(), 0, panels);
    w_->kernels->step(w_->w_hh[l], gates.data(), h_[l].data(), next.data(), c_[l].data(), 0, panels);
    h_[l] = next;
    layer_in = Eigen::Map<const Eigen::VectorXf>(h_[l].data(), H);
  }
  const Eigen::VectorXf y = w_->w2 * layer_in + w_->b2;
  std::array<float, kRootOutputWidth> out{};
  for (int k = 0; k < kRootOutputWidth; ++k)
    out[static_cast<std::size_t>(k)] = k < 2 ? 1.0f / (1.0f + std::exp(-y[k])) : y[k];
  return out;
}

}  // namespace imuposer
