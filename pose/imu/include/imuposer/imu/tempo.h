// Tempo: a motion played faster or slower (issue 32). People walk, reach and turn at their own speed; a
// window used at tempo factor f shows the motion f times as fast: output frame i is source time i·f
// (frames at the same rate). Positions p'(t) = p(f t), so free acceleration scales with f²
// (a'(t) = f² a(f t)); orientations and poses are the source's, sampled at the new times (slerp).
// Applied in the training loop to the shards' 25 Hz IMUs (docs/pose-model.md, "Augmentations" measures the
// cost against resynthesizing); the synthesis's 5-frame moving average then spans 5 / f frames of the new
// motion (6.25 at f = 0.8, 4 at 1.25) instead of 5.
#pragma once
#include <random>
#include <vector>

#include "imuposer/imu/imu_synthesis.h"

namespace imuposer {

// Where output frame i reads its source: (1 − u) · x[frame] + u · x[frame + 1] (u = 0 on the last).
struct TempoSample {
  long frame = 0;
  double u = 0;
};

// Samples at source times i · factor for i = 0, 1, … while i · factor ≤ available − 1, at most `wanted`
// (factor > 0; available ≥ 1: at least one sample).
std::vector<TempoSample> tempo_samples(long available, long wanted, double factor);

// `imu` played `factor` times as fast, at most `wanted` frames (−1: as many as it holds): acceleration
// interpolated linearly and scaled by factor², orientations slerped, positions interpolated; same fps.
ImuSequence change_tempo(const ImuSequence& imu, double factor, long wanted = -1);

// A tempo range training takes: 0 < low ≤ 1 ≤ high ≤ 4 (NaN: false).
bool valid_tempo_range(double low, double high);

// The factor of one window use: log-uniform in [low, high] (so f and 1/f are equally likely when
// low = 1/high); exactly 1 when low = high = 1, with no draw.
double draw_tempo(double low, double high, std::mt19937_64& rng);

}  // namespace imuposer
