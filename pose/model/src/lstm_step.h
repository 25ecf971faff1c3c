// The LSTM arithmetic of the hand-written inference path on raw float arrays: the input projection
// of a window and one recurrent step. No Eigen types, so the AVX2/FMA versions can live in a
// normally compiled file behind __attribute__((target)) and be chosen at run time (compiling an Eigen
// file with -mavx2 changes Eigen's alignment and breaks its ABI across files).
//
// Layout: a gate weight (W_ih 4H × in or W_hh 4H × H, PyTorch's gate order i, f, g, o) is packed
// into panels of kPanelUnits hidden units; panel p holds, for every input column j, the
// 4·kPanelUnits rows [i, f, g, o] of units p·kPanelUnits … +kPanelUnits−1 contiguously (zero rows
// pad the last panel). A panel yields complete gates for its units, so the cell update follows at
// once, and a range of panels is a unit of work another thread can take.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace imuposer::lstm {

inline constexpr int kPanelUnits = 16;

struct PackedGates {
  int hidden = 0;           // H
  int cols = 0;             // input width
  int panels = 0;           // ceil(H / kPanelUnits)
  std::vector<float> data;  // panels × cols × 4·kPanelUnits (empty once halved)
  // The same values as IEEE binary16 bits (to_half), for Kernels::step_half; empty otherwise.
  std::vector<std::uint16_t> half;
};

// `w`: 4H × cols, row-major.
PackedGates pack_gates(const float* w, int hidden, int cols);
// `w` with its values rounded to binary16 (round to nearest even) and kept only in `half`: half the
// bytes a recurrent step streams, which bounds its speed once W_hh outgrows the core's cache (H ≥ 256).
PackedGates to_half(PackedGates w);

struct Kernels {
  // For panels [panel_begin, panel_end): out[t·4H + gate·H + unit] = bias[gate·H + unit] +
  // Σ_j W[gate·H + unit][j]·x[t·x_stride + j] for t < frames (out: frames × 4H, gate order i, f, g, o).
  void (*project)(const PackedGates& w, const float* bias, const float* x, int x_stride, int frames, float* out,
                  int panel_begin, int panel_end);
  // For panels [panel_begin, panel_end): gates = W_hh·h_prev + x_gates (x_gates: 4H, from project);
  // c ← σ(f)·c + σ(i)·tanh(g); h_next ← σ(o)·tanh(c). h_prev (H) and h_next (H) must not alias; c is H.
  void (*step)(const PackedGates& w_hh, const float* x_gates, const float* h_prev, float* h_next, float* c,
               int panel_begin, int panel_end);
  // As step, for a w_hh from to_half (its binary16 values widened to float; float arithmetic).
  void (*step_half)(const PackedGates& w_hh, const float* x_gates, const float* h_prev, float* h_next, float* c,
                    int panel_begin, int panel_end);
  const char* name;
};

// Kernels by name — "avx512" (AVX-512F), "avx2+fma", "portable" — falling back to the best this CPU
// runs at or below the one named; "" is the fastest this CPU runs.
const Kernels& kernels(const std::string& name = "");
// The names this CPU runs, portable first.
std::vector<std::string> available_kernels();

}  // namespace imuposer::lstm
