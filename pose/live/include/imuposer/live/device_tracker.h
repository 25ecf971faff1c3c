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
//            no status ever → a pocket (the paper's most common case), side from its setup
//            side: the setup's, except when a watch is worn and the phone reported uwb (the watch–phone
//            distance): in a hand, the watch's side when uwb ≤ hand_uwb_m, else the other; in a
//            pocket, the watch's side when uwb ≤ pocket_uwb_m, else the other
// Two claims on one location: the watch feeds the wrist it is on (a phone in that hand too adds no
// location), the earbuds feed the head.
#pragma once
#include <array>
#include <optional>

#include "imuposer/imu/device_model.h"
#include "imuposer/live/packet.h"

namespace imuposer {

struct TrackingOptions {
  double timeout_s = 0.5;      // no IMU packet this long: the device is gone (12 ticks at 25 Hz)
  double hand_uwb_m = 0.25;    // phone in the watch's hand: a hand's width from the wrist
  double pocket_uwb_m = 0.45;  // phone in the watch side's pocket, arms hanging (the far pocket is ≳ 0.5 m)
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

 private:
  struct Device {
    bool known = false;
    Side side = Side::left;
    double last_imu = -1e300;
    bool status_seen = false;
    StatusPacket status;  // the latest value of each field
  };
  Device* device_for(DeviceKind kind, Side side);
  TrackingOptions o_;
  std::array<Device, kDeviceKinds> devices_;
  int ignored_ = 0;
};

}  // namespace imuposer
