#include "imuposer/live/device_stream.h"

#include <algorithm>

namespace imuposer {

DeviceStream::DeviceStream(StreamOptions options) : o_(options) {}

void DeviceStream::add(const StreamSample& s, double arrival_time) {
  if (!samples_.empty() && s.sensor_time < samples_.back().sensor_time - o_.restart_s) {
    samples_.clear();  // the app restarted: its sensor clock began again
    offset_.reset();
    ++restarts_;
  }
  StreamSample sample = s;
  sample.arrival_offset = arrival_time - s.sensor_time;
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), s.sensor_time,
                                   [](const StreamSample& a, double t) { return a.sensor_time < t; });
  if (it != samples_.end() && it->sensor_time == s.sensor_time) {
    ++duplicates_;
    return;
  }
  if (it != samples_.end()) ++late_;
  samples_.insert(it, sample);
  while (samples_.size() > 2 && (samples_.front().sensor_time < samples_.back().sensor_time - o_.keep_s ||
                                 samples_.size() > o_.max_samples))
    samples_.pop_front();
  double offset = samples_.front().arrival_offset;
  for (const StreamSample& k : samples_) offset = std::min(offset, k.arrival_offset);
  offset_ = offset;
}

std::optional<double> DeviceStream::newest_time() const {
  if (samples_.empty()) return std::nullopt;
  return samples_.back().sensor_time + *offset_;
}

std::optional<StreamSample> DeviceStream::at(double t) const {
  if (samples_.empty()) return std::nullopt;
  constexpr double kEps = 1e-6;  // seconds: receiver − offset arithmetic must not miss an end sample
  double st = t - *offset_;      // in sensor time
  if (st < samples_.front().sensor_time - kEps || st > samples_.back().sensor_time + o_.hold_s) return std::nullopt;
  if (st >= samples_.back().sensor_time) return samples_.back();  // held while the next is in flight
  st = std::max(st, samples_.front().sensor_time);
  auto hi = std::lower_bound(samples_.begin(), samples_.end(), st,
                             [](const StreamSample& a, double x) { return a.sensor_time < x; });
  if (hi->sensor_time == st) return *hi;
  const auto lo = std::prev(hi);
  const double span = hi->sensor_time - lo->sensor_time;
  if (span > o_.max_gap_s) return std::nullopt;
  const double u = (st - lo->sensor_time) / span;
  StreamSample out;
  out.sensor_time = st;
  out.orientation = lo->orientation.slerp(u, hi->orientation);
  out.acceleration = (1 - u) * lo->acceleration + u * hi->acceleration;
  return out;
}

}  // namespace imuposer
