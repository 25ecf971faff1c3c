// The live system's core without the network: datagrams in (live/packet.h), a pose out per tick.
//
// Per tick at receiver time `now` (25 Hz): the device tracker says which device is where; each present
// location takes its device's sample at now − delay_s (live/device_stream.h: interpolated on the
// devices' own clocks), calibrated into the model's frames (live/calibration.h); the 125-tick window
// of model input ends with that row; the network's last frame of the window (the online path,
// model/eigen_pose_network.h) gives the pose, refined against the same orientations (PoseRefiner).
//
// The window and changing locations: each tick's row is kept per location, and the window is rebuilt
// every tick masked to the current locations. A device that leaves contributes nothing from that tick on,
// its past rows included (the model was trained on windows of one combination: a window half with,
// half without a location is not what it saw); one that joins contributes from when it joined (zeros
// before, as a location without data). Absent locations are zeros, as in training.
#pragma once
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "imuposer/body/pose.h"
#include "imuposer/live/calibration.h"
#include "imuposer/live/device_stream.h"
#include "imuposer/live/device_tracker.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/scoring/refinement.h"

namespace imuposer {

class EigenPoseNetwork;
class EigenRootNetwork;
class RootTracker;
struct SlidingWindowCache;

struct LivePoseOptions {
  // How far behind `now` the devices are read: 0 takes each device's newest sample (lowest latency: a
  // packet is in the next tick's pose); 0.06 lets the samples around the read time arrive, so values are
  // interpolated across network jitter instead of held.
  double delay_s = 0;
  bool refine = true;
  RefineOptions refinement;
  TrackingOptions tracking;
  StreamOptions stream;
  double calibration_s = 1.5;   // the still interval calibrate() takes (the official receiver: 30 samples)
  int threads = 1;              // the network's (EigenPoseNetwork): 1 keeps ticks steady on shared cores
  bool fp16_recurrent = false;  // EigenPoseNetwork::Recurrent::fp16: ~half a tick's time at H = 512
  // IMU samples one device may add between two ticks (more: counted as too_frequent, dropped). The apps
  // send 25–100 Hz (≤ 4 a tick); 64 a tick (1,600 Hz) passes a burst after a Wi-Fi stall, and keeps a
  // flood (20,000 datagrams/s of tiny sensor steps) from stalling the clock: what a device costs a tick
  // is bounded by count, not only by the time its samples span.
  int max_samples_per_tick = 64;
  // Root motion (issue 31): when set and the model has a root-motion network, each tick's pose carries the
  // root's translation — the network stepped one frame per tick (eigen_root_network.h, its state restarted
  // when the locations change or devices return after a tick without any: it was trained on windows of one
  // combination) and tracked on this body (root_motion.h's RootTracker; the stream starts at x = z = 0, and a run
  // after a gap goes on from where the last one ended, without a step across the gap). Must outlive the poser.
  const BodyModel* root_body = nullptr;
};

struct LiveFrame {
  long tick = 0;
  double time = 0;  // receiver seconds
  LocationSet locations;
  std::array<std::optional<DeviceSlot>, kLocationCount> feeds;
  // The calibrated input of this tick per location (acceleration m/s² and orientation in the model's
  // world), for locations in `locations`.
  std::array<Eigen::Vector3d, kLocationCount> acceleration;
  std::array<Eigen::Matrix3d, kLocationCount> orientation;
  // 24 SMPL local rotations, identity without devices; translation: the tracked root (root_body and a model
  // with root motion; held while no device is present), else zero.
  Pose pose;
};

struct LiveCounters {
  long datagrams = 0, imu = 0, status = 0, stops = 0;
  std::array<long, kPacketErrorKinds> errors{};  // by PacketError
  long ticks = 0, ticks_without_devices = 0;
};

class LivePoser {
 public:
  // Keeps a reference to `model`.
  LivePoser(const PoseModel& model, LivePoseOptions options = {});
  ~LivePoser();
  LivePoser(const LivePoser&) = delete;
  LivePoser& operator=(const LivePoser&) = delete;

  // One datagram received at receiver time `now`. Never throws for bad bytes: counted by kind.
  // Returns the error (PacketError::none for a packet).
  PacketError on_datagram(std::string_view datagram, double now);
  // A datagram the receiver dropped before parsing (not_allowed: a source outside `live --allow`): counted
  // with the rest.
  void count_dropped(PacketError why) {
    ++counters_.datagrams;
    ++counters_.errors[static_cast<int>(why)];
  }
  // Reference calibration of every device with samples: its mean orientation over the last calibration_s
  // becomes its rest orientation (the user stands still in the rest pose, facing forward). Returns the
  // number of devices calibrated; `spread_deg` gets the largest spread (a moving device shows here).
  int calibrate(double now, double* spread_deg = nullptr);
  void set_calibration(DeviceSlot slot, const DeviceCalibration& c);
  // Two-step calibration (live/calibration.h), for devices worn at any angle. Step one: every device lies
  // flat, screen up, its top pointing where the user will face (lying_flat_orientation); its mean
  // orientation over the last calibration_s is kept. Step two: the devices worn, the user standing still
  // in the rest pose, facing that way: each device with a step one gets its world and its bone-to-device
  // offset. Both return the number of devices and the largest spread, as calibrate().
  int calibrate_lying(double now, double* spread_deg = nullptr);
  int calibrate_worn(double now, double* spread_deg = nullptr);
  // D of step one: device frame → model world for a device lying flat, screen up (device z → +Y), its
  // top forward (device y → +Z), its right edge to the user's right (device x → −X).
  static Eigen::Matrix3d lying_flat_orientation();

  LiveFrame tick(double now);

  const LiveCounters& counters() const { return counters_; }
  const DeviceTracker& tracker() const { return tracker_; }

 private:
  struct Row {  // one tick's calibrated input per location (nullopt: no device there)
    std::array<std::optional<std::pair<Eigen::Vector3d, Eigen::Matrix3d>>, kLocationCount> at;
  };
  static int key(DeviceSlot s) { return static_cast<int>(s.device) * 2 + static_cast<int>(s.side); }
  const PoseModel& model_;
  LivePoseOptions o_;
  std::unique_ptr<EigenPoseNetwork> net_;
  std::unique_ptr<SlidingWindowCache> net_cache_;  // the window's first-layer gates, kept across ticks
  std::unique_ptr<EigenRootNetwork> root_net_;     // root motion (root_body and a model with it), else null
  std::unique_ptr<RootTracker> root_tracker_;
  LocationSet root_locations_;                      // the locations root_net_'s state has seen (none: restart)
  Eigen::Vector3d root_ = Eigen::Vector3d::Zero();  // the last tick's root translation
  DeviceTracker tracker_;
  PoseRefiner refiner_;
  std::map<int, DeviceStream> streams_;
  std::map<int, DeviceCalibration> calibrations_;
  std::map<int, std::vector<Eigen::Quaterniond>> lying_;  // step one of the two-step calibration
  // The samples of each device over the last calibration_s (devices with ≥ 3), and their largest spread.
  std::map<int, std::vector<Eigen::Quaterniond>> still_samples(double now, double* spread_deg);
  void keep_calibration(int k, const DeviceCalibration& c);  // also the phone's vertical for the tracker
  std::deque<Row> window_;
  std::map<int, int> samples_this_tick_;  // per device, reset by tick()
  LiveCounters counters_;
};

}  // namespace imuposer
