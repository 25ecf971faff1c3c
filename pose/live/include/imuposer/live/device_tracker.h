// Active device tracking (the paper's § "Active Device Tracking"): from what the devices report —
// their IMU streams and status messages (live/packet.h) — which device is where, each tick.
//
// A device is one stream: its kind and the side its app was set to (the official receiver's slots
// Left_phone, Right_watch, …); that side is the user's setup — the wrist the watch is on, the pocket
// and hand the phone goes in — unless a measurement says otherwise. Only the first phone, watch and
// earbuds seen are tracked (the model has one of each); later ones are ignored and counted.
//
// Rules, in order, per tick (`now`, seconds on the clock the caller feeds the packets with):
//   absent   no IMU packet for `timeout_s`, or the device reported connected=off
//   earbuds  present → head
//   watch    present and not moving=off (the watch's off-wrist report) → its wrist
//   phone    in a call (call=on) with proximity=near, and no earbuds → head (with earbuds the call
//            goes through them: the phone is placed by the next rules)
//            screen=on → a hand;  screen=off with proximity=near → a pocket;  screen=off with
//            proximity=far → absent (on a table, in a bag)
//            no status ever → where its motion says (live/placement_classifier.h: a pocket or a hand,
//            once 2 s of its IMU have arrived; a pocket before, the paper's most common case; with
//            TrackingOptions::imu_fallback off, always a pocket), side from its setup
//            side: the setup's, except when a watch is worn and the phone reports uwb (the watch–phone
//            distance): in a hand, the watch's side when the median of the readings of the last
//            uwb_window_s is ≤ hand_uwb_m, else the other; in a pocket, by the evidence of every reading
//            since the phone went into it (pocket_side_evidence below): the watch's side when it favours
//            that side, the other when it favours the other, the setup's while it is even
// The pocket side is a sequential likelihood-ratio test: walking, the wrist swings close to its own
// side's pocket (~0.28 ± 0.08 m on the default body's IMU sites) but stays at a steady ~0.38 ± 0.04 m
// from the other; each reading ≤ pocket_uwb_far_m adds the log-ratio of the two Gaussians (each widened
// by the ranging error uwb_sigma_m; weighted by the time since the previous reading over
// uwb_correlation_s, at most 1), readings beyond (the arms away from the body: a squat, reaching
// out; ~0.5–0.8 m from either pocket) add nothing. The sum is held within ±pocket_evidence_max and
// fades between readings (pocket_evidence_fade_s; its sign, the decision, stays), so a phone moved from
// one pocket to the other without leaving the pocket state is followed within seconds; it restarts at
// 0 whenever the phone leaves its pocket (screen on, proximity far, a call at the ear, disconnected or
// timed out); readings while the watch is not worn add nothing.
// Proximity is debounced (TrackingOptions::proximity_settle_s); the first reading counts at once.
// Two claims on one location: the watch feeds the wrist it is on (a phone in that hand too adds no
// location), the earbuds feed the head.
#pragma once
#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <utility>

#include "imuposer/imu/device_model.h"
#include "imuposer/live/packet.h"
#include "imuposer/live/placement_classifier.h"

namespace imuposer {

struct TrackingOptions {
  double timeout_s = 0.5;    // no IMU packet this long: the device is gone (12 ticks at 25 Hz)
  double hand_uwb_m = 0.25;  // phone in the watch's hand: a hand's width from the wrist
  // The watch–phone distance with the phone in a pocket, walking: to the watch side's pocket, and to
  // the other (the default body's IMU sites; over the 11 CMU subject-7 walks the medians are 0.21–0.41
  // and 0.36–0.42 m, the spreads within a walk 0.04–0.10 and 0.01–0.04 m).
  double pocket_uwb_own_m = 0.28, pocket_uwb_own_sd_m = 0.08;
  double pocket_uwb_other_m = 0.38, pocket_uwb_other_sd_m = 0.04;
  double uwb_sigma_m = 0.08;       // the ranging's own error (UWB on phones: ~0.05–0.1 m)
  double pocket_uwb_far_m = 0.45;  // beyond: the arms are away from the body, no evidence either way
  double pocket_reading_max = 2;   // one reading's log-ratio is held within ± this (Gaussian tails)
  double pocket_evidence_max = 4;  // the sum's bound (log odds; e^4 ≈ 55 : 1)
  // The body's distances change over about this long: readings closer together count as a share of
  // one (their errors average, their geometry is the same), so faster ranging is not overconfident.
  double uwb_correlation_s = 0.5;
  // The evidence fades by e^(−Δt / this) between readings: an old stay's evidence gives way quickly,
  // and with no new evidence (a squat) its sign, the decision, stays.
  double pocket_evidence_fade_s = 10;
  double uwb_window_s = 3;  // the hand's median
  // A changed proximity reading counts once a later status message, at least this much later, repeats it
  // (proximity sensors flicker; one message alone never moves the phone). 0: every reading at once.
  double proximity_settle_s = 0.3;
  bool imu_fallback = true;  // place a phone without status by its motion (needs the shipped placement model)
};

struct DeviceSlot {
  DeviceKind device = DeviceKind::phone;
  Side side = Side::left;
  bool operator==(const DeviceSlot& o) const { return device == o.device && side == o.side; }
};

struct TrackingResult {
  Arrangement arrangement{Phone::none, Watch::none, Earbuds::none};
  LocationSet locations;                                        // arrangement.locations()
  std::array<std::optional<DeviceSlot>, kLocationCount> feeds;  // which device feeds each location
};

class DeviceTracker {
 public:
  explicit DeviceTracker(TrackingOptions options = {});

  // Feed every parsed packet, in arrival order, with the receiver's clock `now` (seconds).
  void on_imu(const ImuPacket& p, double now);
  void on_status(const StatusPacket& s, double now);
  // Where each device is at `now`.
  TrackingResult locate(double now) const;

  int ignored_devices() const { return ignored_; }  // streams beyond one phone, watch and earbuds
  // The vertical of the phone's device world (default Z, the OSes'; after calibration, the calibrated one).
  void set_phone_world_up(const Eigen::Vector3d& up);

 private:
  struct Device {
    bool known = false;
    Side side = Side::left;
    double last_imu = -1e300;
    bool status_seen = false;
    StatusPacket status;                        // the latest value of each field (proximity: the settled one)
    std::deque<std::pair<double, double>> uwb;  // (receiver time, metres) of the last uwb_window_s
    double pocket_evidence = 0;                 // log odds of the watch side's pocket, this pocket stay
    double last_uwb = -1e300;                   // receiver time of the last uwb reading
    std::optional<bool> proximity_pending;      // a changed proximity reading, since `pending_since`
    double pending_since = 0;
  };
  enum class PhonePlace { none, hand, pocket, head };
  Device* device_for(DeviceKind kind, Side side);
  bool present(DeviceKind kind, double now) const;
  bool watch_worn(double now) const;                // present and not moving=off
  PhonePlace phone_place(double now) const;         // the phone rules above, before the side
  double pocket_side_evidence(double uwb_m) const;  // one reading's log-ratio, watch side : other
  TrackingOptions o_;
  std::array<Device, kDeviceKinds> devices_;
  std::shared_ptr<PlacementTracker> placement_;  // the phone's fallback (null: off, or no model in the build)
  int ignored_ = 0;
};

}  // namespace imuposer
