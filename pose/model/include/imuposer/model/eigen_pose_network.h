// A hand-written inference path over a PoseModel's weights (float32 arithmetic; the recurrent weights
// optionally stored as fp16, below): the same network, for the
// online case where only a window's last frame is needed. For that frame the second layer's
// backward direction has seen one step, so it runs one cell instead of 125; the first layer's two
// directions run on two threads, the second layer's forward direction is split between them. The
// LSTM arithmetic is hand-vectorized (AVX-512 or AVX2 + FMA, chosen at run time; portable C++ otherwise);
// the small Linear layers are Eigen products.
// Held equal to libtorch within 1e-4 (float32 weights) by tests/model/eigen_pose_network_test.cpp.
// fp16 weights pay only with the vector kernels (AVX2 + F16C or AVX-512); the portable kernel widens
// each weight in software.
#pragma once
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "imuposer/model/pose_model.h"

namespace imuposer {

namespace lstm {
struct Kernels;
}

// What consecutive online steps on a sliding window share: the first layer's input gates of each
// frame (its input projection, frames × 4H per direction — ~30 % of a step's arithmetic at H = 512
// but ~6 % of its time: the recurrent steps are bound by memory, not arithmetic)
// depend on that frame's input row alone. Owned by the caller, one per stream of windows; starts empty.
struct SlidingWindowCache {
  const void* network = nullptr;  // the EigenPoseNetwork that filled it (another one: nothing is reused)
  ModelMatrix window;             // the previous step's window
  // Its gates (frames × 4H: forward, backward), a ring: frame t's row is (first + t) % frames, so that
  // sliding by one frame overwrites the oldest row instead of moving the others.
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> gates[2];
  Eigen::Index first = 0;
  long reused_rows = 0;  // rows taken from the cache so far, over all steps
};

class EigenPoseNetwork {
 public:
  // `kernel`: "" for the fastest this CPU runs, or one of available_kernels() (tests hold all equal).
  // `threads`: 2 runs the two directions (and the last layer's panels) on two threads, which meet
  // after every recurrent step — fastest on two idle cores, slow when the cores are shared (a barrier
  // waits for a descheduled thread): 1 keeps to the calling thread (the live mode's default).
  // `recurrent`: fp16 keeps the LSTMs' recurrent weights (W_hh) as binary16 and widens them as they
  // are read — half the bytes each step streams, about half a step's time once W_hh outgrows the core's
  // cache (H ≥ 256); arithmetic stays float32. Outputs move by ~1e-3 (tests/model bound it).
  enum class Recurrent { fp32, fp16 };
  explicit EigenPoseNetwork(const PoseModel& model, const std::string& kernel = "", int threads = 2,
                            Recurrent recurrent = Recurrent::fp32);
  ~EigenPoseNetwork();

  // The whole sequence (frames × 60 → frames × 144), as PoseModel::predict_offline.
  ModelMatrix forward(const ModelMatrix& input) const;
  // Output (144) of the last frame of `window` (frames × 60, at most a window's length): one online
  // step, as PoseModel::predict_online's row for that frame. With `cache`, the gates of rows equal to
  // the previous step's (the window the same, grown or slid by one frame, rows compared exactly) are
  // reused and only the new frame is projected; any other window is projected whole. The result is
  // the same either way.
  Eigen::VectorXf last_frame(const ModelMatrix& window, SlidingWindowCache* cache = nullptr) const;

  const char* kernel_name() const;  // "avx512", "avx2+fma" or "portable"
  static std::vector<std::string> available_kernels();

 private:
  using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  struct Direction;
  // Hidden states (frames × H) of one direction over `x` (frames × in); reverse runs from the end.
  // `gates`: the input gates (frames × 4H) when already projected — a ring whose frame 0 is row
  // `first`; `x` is then not read (it may be empty) — else null.
  Matrix run(const Direction& d, const Matrix& x, bool reverse, bool two_threads, const Matrix* gates = nullptr,
             Eigen::Index first = 0) const;
  // Layer `layer`'s output (frames × 2H: forward, backward) for its input `x`, directions in parallel;
  // `gates`: both directions' input gates when already projected (as `run`), else null.
  Matrix both_directions(int layer, const Matrix& x, const Matrix* gates = nullptr, Eigen::Index first = 0) const;
  // The first layer's input gates of `window` into cache.gates, computing the first layer's input
  // (Linear + ReLU) and its projection for the frames the cache does not hold only.
  void first_layer_gates(const ModelMatrix& window, SlidingWindowCache& cache) const;
  Matrix first_layer_input(const ModelMatrix& input) const;

  const lstm::Kernels* kernels_;
  bool two_threads_ = true;
  int hidden_ = 0, layers_ = 0;
  Matrix w1_;  // H × 60
  Eigen::VectorXf b1_;
  std::vector<std::shared_ptr<const Direction>> forward_, backward_;  // per layer
  Matrix w2_;                                                         // 144 × 2H
  Eigen::VectorXf b2_;
};

}  // namespace imuposer
