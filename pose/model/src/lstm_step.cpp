#include "lstm_step.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#define IMUPOSER_LSTM_AVX2 1
#endif

namespace imuposer::lstm {
namespace {

constexpr int kPanelRows = 4 * kPanelUnits;

std::size_t panel_offset(const PackedGates& w, int panel) {
  return static_cast<std::size_t>(panel) * w.cols * kPanelRows;
}
int panel_units(const PackedGates& w, int panel) {
  return std::min(kPanelUnits, w.hidden - panel * kPanelUnits);
}

// The 4·kPanelUnits values of `v` (4H, gate order i, f, g, o) that belong to `panel`, zero-padded.
void gather_panel(const float* v, int hidden, int panel, float* out) {
  const int first = panel * kPanelUnits, units = std::min(kPanelUnits, hidden - first);
  for (int gate = 0; gate < 4; ++gate) {
    float* o = out + gate * kPanelUnits;
    std::memcpy(o, v + static_cast<std::size_t>(gate) * hidden + first,
                sizeof(float) * static_cast<std::size_t>(units));
    std::fill(o + units, o + kPanelUnits, 0.0f);
  }
}

// Writes a panel's gate values `g` back to their places in `v` (4H).
void scatter_panel(const float* g, int hidden, int panel, float* v) {
  const int first = panel * kPanelUnits, units = std::min(kPanelUnits, hidden - first);
  for (int gate = 0; gate < 4; ++gate)
    std::memcpy(v + static_cast<std::size_t>(gate) * hidden + first, g + gate * kPanelUnits,
                sizeof(float) * static_cast<std::size_t>(units));
}

float sigmoid(float v) {
  return 1.0f / (1.0f + std::exp(-v));
}

// The cell update of one panel's units from its complete gates `g` (kPanelRows).
void cell_update(const float* g, int first, int units, float* h_next, float* c) {
  for (int u = 0; u < units; ++u) {
    const float i = sigmoid(g[u]), f = sigmoid(g[kPanelUnits + u]), cand = std::tanh(g[2 * kPanelUnits + u]),
                o = sigmoid(g[3 * kPanelUnits + u]);
    float& cu = c[first + u];
    cu = f * cu + i * cand;
    h_next[first + u] = o * std::tanh(cu);
  }
}

void project_portable(const PackedGates& w, const float* bias, const float* x, int x_stride, int frames, float* out,
                      int panel_begin, int panel_end) {
  const std::size_t out_stride = 4 * static_cast<std::size_t>(w.hidden);
  for (int p = panel_begin; p < panel_end; ++p) {
    const float* panel = w.data.data() + panel_offset(w, p);
    for (int t = 0; t < frames; ++t) {
      float g[kPanelRows];
      gather_panel(bias, w.hidden, p, g);
      const float* xt = x + static_cast<std::size_t>(t) * x_stride;
      for (int j = 0; j < w.cols; ++j)
        for (int r = 0; r < kPanelRows; ++r) g[r] += panel[static_cast<std::size_t>(j) * kPanelRows + r] * xt[j];
      scatter_panel(g, w.hidden, p, out + t * out_stride);
    }
  }
}

float widen(float v) {
  return v;
}
float widen(std::uint16_t bits) {
  _Float16 h;
  std::memcpy(&h, &bits, sizeof h);
  return static_cast<float>(h);
}

// The weights a step reads: float (PackedGates::data) or binary16 bits (PackedGates::half).
template <typename W>
const std::vector<W>& weights_of(const PackedGates& w);
template <>
const std::vector<float>& weights_of(const PackedGates& w) {
  return w.data;
}
template <>
const std::vector<std::uint16_t>& weights_of(const PackedGates& w) {
  return w.half;
}

template <typename W>
void step_portable(const PackedGates& w, const float* x_gates, const float* h_prev, float* h_next, float* c,
                   int panel_begin, int panel_end) {
  for (int p = panel_begin; p < panel_end; ++p) {
    float g[kPanelRows];
    gather_panel(x_gates, w.hidden, p, g);
    const W* panel = weights_of<W>(w).data() + panel_offset(w, p);
    for (int j = 0; j < w.cols; ++j)
      for (int r = 0; r < kPanelRows; ++r)
        g[r] += widen(panel[static_cast<std::size_t>(j) * kPanelRows + r]) * h_prev[j];
    cell_update(g, p * kPanelUnits, panel_units(w, p), h_next, c);
  }
}

#ifdef IMUPOSER_LSTM_AVX2
#define IMUPOSER_AVX2 __attribute__((target("avx2,fma,f16c")))

// exp(x), clamped to |x| ≤ 88: range reduction by ln 2 (Cody–Waite split) and a degree-5 minimax
// polynomial on [−ln2/2, ln2/2] (the Cephes coefficients); relative error ~1e-7, as float std::exp.
IMUPOSER_AVX2 inline __m256 exp_avx2(__m256 x) {
  x = _mm256_min_ps(_mm256_max_ps(x, _mm256_set1_ps(-88.0f)), _mm256_set1_ps(88.0f));
  const __m256 n = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)),
                                   _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256 r = _mm256_fnmadd_ps(n, _mm256_set1_ps(0.693359375f), x);
  r = _mm256_fnmadd_ps(n, _mm256_set1_ps(-2.12194440e-4f), r);
  __m256 p = _mm256_set1_ps(1.9875691500e-4f);
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.3981999507e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(8.3334519073e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(4.1665795894e-2f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.6666665459e-1f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(5.0000001201e-1f));
  p = _mm256_fmadd_ps(p, _mm256_mul_ps(r, r), _mm256_add_ps(r, _mm256_set1_ps(1.0f)));
  const __m256i e = _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
  return _mm256_mul_ps(p, _mm256_castsi256_ps(e));
}

IMUPOSER_AVX2 inline __m256 sigmoid_avx2(__m256 x) {
  const __m256 one = _mm256_set1_ps(1.0f);
  return _mm256_div_ps(one, _mm256_add_ps(one, exp_avx2(_mm256_sub_ps(_mm256_setzero_ps(), x))));
}

// tanh(x) = 2σ(2x) − 1: absolute error ~1e-7 near 0, all the network's tolerance needs.
IMUPOSER_AVX2 inline __m256 tanh_avx2(__m256 x) {
  const __m256 two = _mm256_set1_ps(2.0f);
  return _mm256_fmsub_ps(two, sigmoid_avx2(_mm256_mul_ps(two, x)), _mm256_set1_ps(1.0f));
}

// NF frames × 32 rows (half a panel) of a projection: 4·NF accumulators, each panel column loaded
// once for the NF frames.
template <int NF>
IMUPOSER_AVX2 void project_half(const PackedGates& w, int p, int half, const float* bias_panel, const float* x,
                                int x_stride, int t0, float* out_panel_rows /* NF × kPanelRows */) {
  // Fully unrolled so the accumulators stay in registers.
  __m256 acc[NF][4];
#pragma GCC unroll 4
  for (int f = 0; f < NF; ++f)
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) acc[f][k] = _mm256_loadu_ps(bias_panel + 32 * half + 8 * k);
  const float* col = w.data.data() + panel_offset(w, p) + 32 * half;
  const float* xs[NF];
#pragma GCC unroll 4
  for (int f = 0; f < NF; ++f) xs[f] = x + static_cast<std::size_t>(t0 + f) * x_stride;
  const int cols = w.cols;
  for (int j = 0; j < cols; ++j, col += kPanelRows) {
    const __m256 w0 = _mm256_loadu_ps(col), w1 = _mm256_loadu_ps(col + 8), w2 = _mm256_loadu_ps(col + 16),
                 w3 = _mm256_loadu_ps(col + 24);
#pragma GCC unroll 4
    for (int f = 0; f < NF; ++f) {
      const __m256 xj = _mm256_broadcast_ss(xs[f] + j);
      acc[f][0] = _mm256_fmadd_ps(w0, xj, acc[f][0]);
      acc[f][1] = _mm256_fmadd_ps(w1, xj, acc[f][1]);
      acc[f][2] = _mm256_fmadd_ps(w2, xj, acc[f][2]);
      acc[f][3] = _mm256_fmadd_ps(w3, xj, acc[f][3]);
    }
  }
#pragma GCC unroll 4
  for (int f = 0; f < NF; ++f)
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) _mm256_storeu_ps(out_panel_rows + f * kPanelRows + 32 * half + 8 * k, acc[f][k]);
}

IMUPOSER_AVX2 void project_avx2(const PackedGates& w, const float* bias, const float* x, int x_stride, int frames,
                                float* out, int panel_begin, int panel_end) {
  static_assert(kPanelRows == 64, "two halves of 32 rows per panel");
  constexpr int kBlock = 3;  // 12 accumulators + 4 weight vectors + a broadcast fit the 16 registers
  const std::size_t out_stride = 4 * static_cast<std::size_t>(w.hidden);
  for (int p = panel_begin; p < panel_end; ++p) {
    float bias_panel[kPanelRows], rows[kBlock * kPanelRows];
    gather_panel(bias, w.hidden, p, bias_panel);
    for (int t = 0; t < frames; t += kBlock) {
      const int n = std::min(kBlock, frames - t);
      for (int half = 0; half < 2; ++half) {
        if (n == 3)
          project_half<3>(w, p, half, bias_panel, x, x_stride, t, rows);
        else if (n == 2)
          project_half<2>(w, p, half, bias_panel, x, x_stride, t, rows);
        else
          project_half<1>(w, p, half, bias_panel, x, x_stride, t, rows);
      }
      for (int f = 0; f < n; ++f) scatter_panel(rows + f * kPanelRows, w.hidden, p, out + (t + f) * out_stride);
    }
  }
}

// The cell update of one panel from its complete gates `a` (8 vectors: i i f f g g o o).
IMUPOSER_AVX2 inline void cell_update_avx2(const __m256* a, int first, int units, float* h_next, float* c) {
  alignas(32) float cell[kPanelUnits] = {}, hid[kPanelUnits];
  std::memcpy(cell, c + first, sizeof(float) * static_cast<std::size_t>(units));
  for (int half = 0; half < 2; ++half) {
    const __m256 i = sigmoid_avx2(a[half]), f = sigmoid_avx2(a[2 + half]), cand = tanh_avx2(a[4 + half]),
                 o = sigmoid_avx2(a[6 + half]);
    const __m256 cn = _mm256_fmadd_ps(f, _mm256_load_ps(cell + 8 * half), _mm256_mul_ps(i, cand));
    _mm256_store_ps(cell + 8 * half, cn);
    _mm256_store_ps(hid + 8 * half, _mm256_mul_ps(o, tanh_avx2(cn)));
  }
  std::memcpy(c + first, cell, sizeof(float) * static_cast<std::size_t>(units));
  std::memcpy(h_next + first, hid, sizeof(float) * static_cast<std::size_t>(units));
}

// 8 weights from `at` as floats.
IMUPOSER_AVX2 inline __m256 load8(const float* at) {
  return _mm256_loadu_ps(at);
}
IMUPOSER_AVX2 inline __m256 load8(const std::uint16_t* at) {
  return _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(at)));
}

template <typename W>
IMUPOSER_AVX2 void step_avx2(const PackedGates& w, const float* x_gates, const float* h_prev, float* h_next, float* c,
                             int panel_begin, int panel_end) {
  for (int p = panel_begin; p < panel_end; ++p) {
    alignas(32) float g[kPanelRows];
    gather_panel(x_gates, w.hidden, p, g);
    __m256 a[8];  // fully unrolled: stays in registers
#pragma GCC unroll 8
    for (int k = 0; k < 8; ++k) a[k] = _mm256_load_ps(g + 8 * k);
    const W* col = weights_of<W>(w).data() + panel_offset(w, p);
    const int cols = w.cols;
    for (int j = 0; j < cols; ++j, col += kPanelRows) {
      const __m256 hj = _mm256_broadcast_ss(h_prev + j);
#pragma GCC unroll 8
      for (int k = 0; k < 8; ++k) a[k] = _mm256_fmadd_ps(load8(col + 8 * k), hj, a[k]);
    }
    cell_update_avx2(a, p * kPanelUnits, panel_units(w, p), h_next, c);
  }
}

#define IMUPOSER_AVX512 __attribute__((target("avx512f,avx2,fma,f16c")))

// AVX-512: a whole panel column is 4 vectors, so 4 frames × 4 accumulators use half the 32 registers.
IMUPOSER_AVX512 void project_avx512(const PackedGates& w, const float* bias, const float* x, int x_stride, int frames,
                                    float* out, int panel_begin, int panel_end) {
  constexpr int kBlock = 4;
  const std::size_t out_stride = 4 * static_cast<std::size_t>(w.hidden);
  const int cols = w.cols;
  for (int p = panel_begin; p < panel_end; ++p) {
    alignas(64) float bias_panel[kPanelRows], rows[kBlock * kPanelRows];
    gather_panel(bias, w.hidden, p, bias_panel);
    const float* panel = w.data.data() + panel_offset(w, p);
    for (int t = 0; t < frames; t += kBlock) {
      const int n = std::min(kBlock, frames - t);
      __m512 acc[kBlock][4];
      const float* xs[kBlock];
#pragma GCC unroll 4
      for (int f = 0; f < kBlock; ++f) {
        xs[f] =
            x + static_cast<std::size_t>(t + std::min(f, n - 1)) * x_stride;  // a short block repeats its last frame
#pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) acc[f][k] = _mm512_load_ps(bias_panel + 16 * k);
      }
      const float* col = panel;
      for (int j = 0; j < cols; ++j, col += kPanelRows) {
        const __m512 w0 = _mm512_loadu_ps(col), w1 = _mm512_loadu_ps(col + 16), w2 = _mm512_loadu_ps(col + 32),
                     w3 = _mm512_loadu_ps(col + 48);
#pragma GCC unroll 4
        for (int f = 0; f < kBlock; ++f) {
          const __m512 xj = _mm512_set1_ps(xs[f][j]);
          acc[f][0] = _mm512_fmadd_ps(w0, xj, acc[f][0]);
          acc[f][1] = _mm512_fmadd_ps(w1, xj, acc[f][1]);
          acc[f][2] = _mm512_fmadd_ps(w2, xj, acc[f][2]);
          acc[f][3] = _mm512_fmadd_ps(w3, xj, acc[f][3]);
        }
      }
#pragma GCC unroll 4
      for (int f = 0; f < kBlock; ++f)
#pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) _mm512_store_ps(rows + f * kPanelRows + 16 * k, acc[f][k]);
      for (int f = 0; f < n; ++f) scatter_panel(rows + f * kPanelRows, w.hidden, p, out + (t + f) * out_stride);
    }
  }
}

// GCC 12's _mm512_cvtph_ps passes _mm512_undefined_ps() as its (fully masked-off) source, which
// -Wmaybe-uninitialized reports wherever it is inlined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// 16 weights from `at` as floats.
IMUPOSER_AVX512 inline __m512 load16(const float* at) {
  return _mm512_loadu_ps(at);
}
IMUPOSER_AVX512 inline __m512 load16(const std::uint16_t* at) {
  return _mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(at)));
}

template <typename W>
IMUPOSER_AVX512 void step_avx512(const PackedGates& w, const float* x_gates, const float* h_prev, float* h_next,
                                 float* c, int panel_begin, int panel_end) {
  for (int p = panel_begin; p < panel_end; ++p) {
    alignas(64) float g[kPanelRows];
    gather_panel(x_gates, w.hidden, p, g);
    __m512 a0 = _mm512_load_ps(g), a1 = _mm512_load_ps(g + 16), a2 = _mm512_load_ps(g + 32),
           a3 = _mm512_load_ps(g + 48);
    const W* col = weights_of<W>(w).data() + panel_offset(w, p);
    const int cols = w.cols;
    for (int j = 0; j < cols; ++j, col += kPanelRows) {
      const __m512 hj = _mm512_set1_ps(h_prev[j]);
      a0 = _mm512_fmadd_ps(load16(col), hj, a0);
      a1 = _mm512_fmadd_ps(load16(col + 16), hj, a1);
      a2 = _mm512_fmadd_ps(load16(col + 32), hj, a2);
      a3 = _mm512_fmadd_ps(load16(col + 48), hj, a3);
    }
    _mm512_store_ps(g, a0);
    _mm512_store_ps(g + 16, a1);
    _mm512_store_ps(g + 32, a2);
    _mm512_store_ps(g + 48, a3);
    __m256 a[8];
    for (int k = 0; k < 8; ++k) a[k] = _mm256_load_ps(g + 8 * k);
    cell_update_avx2(a, p * kPanelUnits, panel_units(w, p), h_next, c);
  }
}
#pragma GCC diagnostic pop
#endif

}  // namespace

PackedGates pack_gates(const float* w, int hidden, int cols) {
  PackedGates p;
  p.hidden = hidden;
  p.cols = cols;
  p.panels = (hidden + kPanelUnits - 1) / kPanelUnits;
  p.data.assign(static_cast<std::size_t>(p.panels) * cols * kPanelRows, 0.0f);
  for (int panel = 0; panel < p.panels; ++panel)
    for (int gate = 0; gate < 4; ++gate)
      for (int u = 0; u < panel_units(p, panel); ++u) {
        const float* row = w + static_cast<std::size_t>(gate * hidden + panel * kPanelUnits + u) * cols;
        for (int j = 0; j < cols; ++j)
          p.data[panel_offset(p, panel) + static_cast<std::size_t>(j) * kPanelRows + gate * kPanelUnits + u] = row[j];
      }
  return p;
}

PackedGates to_half(PackedGates w) {
  w.half.resize(w.data.size());
  for (std::size_t k = 0; k < w.data.size(); ++k) {
    const _Float16 h = static_cast<_Float16>(w.data[k]);  // round to nearest even
    std::memcpy(&w.half[k], &h, sizeof h);
  }
  w.data.clear();
  w.data.shrink_to_fit();
  return w;
}

const Kernels& kernels(const std::string& name) {
  static const Kernels portable_kernels{project_portable, step_portable<float>, step_portable<std::uint16_t>,
                                        "portable"};
#ifdef IMUPOSER_LSTM_AVX2
  static const Kernels avx2_kernels{project_avx2, step_avx2<float>, step_avx2<std::uint16_t>, "avx2+fma"};
  static const Kernels avx512_kernels{project_avx512, step_avx512<float>, step_avx512<std::uint16_t>, "avx512"};
  static const bool has_avx2 =
      __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("f16c");
  static const bool has_avx512 = has_avx2 && __builtin_cpu_supports("avx512f");
  if ((name.empty() || name == "avx512") && has_avx512) return avx512_kernels;
  if ((name.empty() || name == "avx2+fma" || name == "avx512") && has_avx2) return avx2_kernels;
#endif
  return portable_kernels;
}

std::vector<std::string> available_kernels() {
  std::vector<std::string> names{"portable"};
#ifdef IMUPOSER_LSTM_AVX2
  if (kernels("avx2+fma").name != names[0]) names.emplace_back("avx2+fma");
  if (std::string(kernels("avx512").name) == "avx512") names.emplace_back("avx512");
#endif
  return names;
}

}  // namespace imuposer::lstm
