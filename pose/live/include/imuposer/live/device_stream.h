// One device's samples, placed on the receiver's clock and resampled to its ticks (25 Hz).
//
// Time: a sample's receiver time is its sensor time plus the device's clock offset, the smallest
// (arrival − sensor time) among the samples kept (the last keep_s) — the least-delayed packet's — so
// network jitter does not move the samples; and a sender that falls behind (a busy phone, clock drift)
// moves the offset with it within keep_s, instead of leaving every tick after its newest sample. A
// sensor time that jumps back by more than `restart_s` is a restarted app: the stream starts over.
//
// Samples are kept in sensor-time order (late packets are inserted where they belong; an exact duplicate
// is dropped) and values between them are interpolated: orientation by slerp, acceleration linearly.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <deque>
#include <optional>

namespace imuposer {

struct StreamSample {
  double sensor_time = 0;  // seconds, the device's monotonic clock
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double arrival_offset = 0;  // receiver time at arrival − sensor_time (filled by add)
};

struct StreamOptions {
  double max_gap_s = 0.2;  // samples further apart than this are not interpolated across (a dropout)
  double hold_s = 0.5;     // the newest sample is held this long after it (then the device has stopped)
  double keep_s = 2.0;     // samples older than this behind the newest are dropped (bounded memory)
  double restart_s = 1.0;  // a sensor time this far behind the newest: the app restarted
  // At most this many samples are kept (the oldest dropped first): keep_s of a 500 Hz device. Bounds
  // each add's cost when a sender's sensor times step by microseconds.
  std::size_t max_samples = 1024;
};

class DeviceStream {
 public:
  explicit DeviceStream(StreamOptions options = {});

  // A sample with the receiver's clock at its arrival (seconds).
  void add(const StreamSample& s, double arrival_time);
  // The value at receiver time `t`: interpolated between the samples around it; the newest sample held
  // for up to hold_s after it (Wi-Fi and a busy receiver deliver in bursts: the next one is usually in
  // flight); nullopt before the first sample, more than hold_s after the newest (the device has stopped,
  // as the tracker's timeout says too), or inside a dropout (samples around `t` more than max_gap_s apart).
  std::optional<StreamSample> at(double t) const;
  // Receiver time of the newest sample (nullopt when empty).
  std::optional<double> newest_time() const;

  long duplicates() const { return duplicates_; }
  long late() const { return late_; }  // arrived after a newer sample (inserted in place)
  long restarts() const { return restarts_; }
  std::size_t size() const { return samples_.size(); }

 private:
  StreamOptions o_;
  std::deque<StreamSample> samples_;  // sensor-time order
  std::optional<double> offset_;      // receiver time − sensor time
  long duplicates_ = 0, late_ = 0, restarts_ = 0;
};

}  // namespace imuposer
