#include "imuposer/imu/tempo.h"

#include <algorithm>
#include <cmath>

#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/motion/resample_grid.h"

namespace imuposer {

std::vector<TempoSample> tempo_samples(long available, long wanted, double factor) {
  if (!(factor > 0) || available < 1) throw InputError("tempo: the factor must be > 0 and the motion not empty");
  long m = resampled_count(available, factor, 1.0);  // source times i · factor ≤ available − 1
  if (wanted >= 0) m = std::min(m, wanted);
  std::vector<TempoSample> out(static_cast<std::size_t>(m));
  for (long i = 0; i < m; ++i) {
    const auto [k, u] = source_position(i, factor, 1.0, available);
    out[static_cast<std::size_t>(i)] = {k, k + 1 < available ? u : 0.0};
  }
  return out;
}

ImuSequence change_tempo(const ImuSequence& imu, double factor, long wanted) {
  const std::vector<TempoSample> at = tempo_samples(imu.frame_count(), wanted, factor);
  const bool positions = imu.position.size() == imu.acceleration.size();
  ImuSequence out;
  out.fps = imu.fps;
  out.acceleration.resize(at.size());
  out.orientation.resize(at.size());
  if (positions) out.position.resize(at.size());
  const double scale = factor * factor;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const auto k = static_cast<std::size_t>(at[i].frame);
    const double u = at[i].u;
    const std::size_t k1 = u > 0 ? k + 1 : k;
    for (int l = 0; l < kLocationCount; ++l) {
      out.acceleration[i][l] = scale * ((1 - u) * imu.acceleration[k][l] + u * imu.acceleration[k1][l]);
      out.orientation[i][l] = u > 0 ? slerp(imu.orientation[k][l], imu.orientation[k1][l], u) : imu.orientation[k][l];
      if (positions) out.position[i][l] = (1 - u) * imu.position[k][l] + u * imu.position[k1][l];
    }
  }
  return out;
}

bool valid_tempo_range(double low, double high) { return low > 0 && low <= 1 && high >= 1 && high <= 4; }

double draw_tempo(double low, double high, std::mt19937_64& rng) {
  if (low == 1 && high == 1) return 1;
  return std::exp(std::uniform_real_distribution<double>(std::log(low), std::log(high))(rng));
}

}  // namespace imuposer
