#include "imuposer/model/eigen_pose_network.h"

#include <cmath>
#include <thread>

#include "imuposer/pose/error.h"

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

}  // namespace

EigenPoseNetwork::EigenPoseNetwork(const PoseModel& model) {
  const NpzArchive a = model.weights();
  hidden_ = model.architecture().hidden;
  layers_ = model.architecture().layers;
  const Eigen::Index H = hidden_;
  w1_ = weight(a, "linear1.weight", H, kModelInputWidth);
  b1_ = vector(a, "linear1.bias", H);
  for (int l = 0; l < layers_; ++l) {
    const Eigen::Index in = l == 0 ? H : 2 * H;
    for (const bool reverse : {false, true}) {
      const std::string suffix = "_l" + std::to_string(l) + (reverse ? "_reverse" : "");
      Direction d;
      d.w_ih = weight(a, "rnn.weight_ih" + suffix, 4 * H, in);
      d.w_hh = weight(a, "rnn.weight_hh" + suffix, 4 * H, H);
      d.bias = vector(a, "rnn.bias_ih" + suffix, 4 * H) + vector(a, "rnn.bias_hh" + suffix, 4 * H);
      (reverse ? backward_ : forward_).push_back(std::move(d));
    }
  }
  w2_ = weight(a, "linear2.weight", kModelOutputWidth, 2 * H);
  b2_ = vector(a, "linear2.bias", kModelOutputWidth);
}

Matrix EigenPoseNetwork::run(const Direction& d, const Matrix& x, bool reverse) const {
  const Eigen::Index T = x.rows(), H = hidden_;
  // Input projections of every frame at once: T × 4H.
  Matrix gates = x * d.w_ih.transpose();
  gates.rowwise() += d.bias.transpose();
  Matrix h_out(T, H);
  Eigen::VectorXf h = Eigen::VectorXf::Zero(H), c = Eigen::VectorXf::Zero(H), g(4 * H);
  for (Eigen::Index s = 0; s < T; ++s) {
    const Eigen::Index t = reverse ? T - 1 - s : s;
    g.noalias() = d.w_hh * h;
    g += gates.row(t).transpose();
    // Vectorized activations (Eigen's logistic and tanh), gate order i, f, g, o.
    c.array() = g.segment(H, H).array().logistic() * c.array() + g.segment(0, H).array().logistic() * g.segment(2 * H, H).array().tanh();
    h.array() = g.segment(3 * H, H).array().logistic() * c.array().tanh();
    h_out.row(t) = h.transpose();
  }
  return h_out;
}

Matrix EigenPoseNetwork::first_layer_input(const ModelMatrix& input) const {
  Matrix x = input * w1_.transpose();
  x.rowwise() += b1_.transpose();
  return x.cwiseMax(0.0f);
}

ModelMatrix EigenPoseNetwork::forward(const ModelMatrix& input) const {
  check_model_input(input, "predict");
  Matrix x = first_layer_input(input);
  for (int l = 0; l < layers_; ++l) {
    Matrix f, b;
    std::thread other([&] { b = run(backward_[l], x, true); });
    f = run(forward_[l], x, false);
    other.join();
    Matrix next(x.rows(), 2 * hidden_);
    next << f, b;
    x = std::move(next);
  }
  Matrix y = x * w2_.transpose();
  y.rowwise() += b2_.transpose();
  return y;
}

Eigen::VectorXf EigenPoseNetwork::last_frame(const ModelMatrix& window) const {
  check_model_input(window, "predict");
  if (window.rows() == 0 || window.rows() > kModelWindowFrames) throw InputError("an online window has 1 to 125 frames");
  Matrix x = first_layer_input(window);
  const Eigen::Index T = x.rows();
  for (int l = 0; l + 1 < layers_; ++l) {
    Matrix f, b;
    std::thread other([&] { b = run(backward_[l], x, true); });
    f = run(forward_[l], x, false);
    other.join();
    Matrix next(T, 2 * hidden_);
    next << f, b;
    x = std::move(next);
  }
  // Last layer: the forward direction over the window; the backward one only at the last frame,
  // where it has seen that frame alone (one cell from a zero state).
  const int l = layers_ - 1;
  Matrix f_last, b_last;
  std::thread other([&] { b_last = run(backward_[l], x.bottomRows(1), true); });
  f_last = run(forward_[l], x, false).bottomRows(1);
  other.join();
  Eigen::VectorXf last(2 * hidden_);
  last << f_last.transpose(), b_last.transpose();
  return w2_ * last + b2_;
}

}  // namespace imuposer
