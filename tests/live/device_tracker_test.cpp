#include "imuposer/live/device_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

namespace imuposer {
namespace {

ImuPacket imu(DeviceKind k, Side s) {
  ImuPacket p;
  p.device = k;
  p.side = s;
  return p;
}

StatusPacket status(DeviceKind k, Side s) {
  StatusPacket p;
  p.device = k;
  p.side = s;
  return p;
}

std::string where(const DeviceTracker& t, double now) {
  return t.locate(now).locations.name();
}

// At `now`: an IMU packet from the watch (left) and the phone (set up right), then the phone's status —
// screen on (a hand) or off and near (a pocket) — with a UWB reading `uwb`.
void phone_reading(DeviceTracker& t, double now, double uwb, bool screen = false) {
  t.on_imu(imu(DeviceKind::watch, Side::left), now);
  t.on_imu(imu(DeviceKind::phone, Side::right), now);
  StatusPacket s = status(DeviceKind::phone, Side::right);
  s.screen_on = screen;
  s.proximity_near = !screen;
  s.uwb_m = uwb;
  t.on_status(s, now);
}

TEST(DeviceTracker, EachDeviceByItselfFollowsTheRules) {
  DeviceTracker none;
  EXPECT_EQ(none.locate(0).locations.bits, 0);

  DeviceTracker watch;
  watch.on_imu(imu(DeviceKind::watch, Side::left), 0);
  EXPECT_EQ(where(watch, 0.1), "lw");
  EXPECT_EQ(watch.locate(0.1).feeds[0]->device, DeviceKind::watch);
  EXPECT_EQ(where(watch, 0.6), "none");  // no IMU for more than 0.5 s: gone
  StatusPacket off = status(DeviceKind::watch, Side::left);
  off.moving = false;  // the watch's off-wrist report
  watch.on_imu(imu(DeviceKind::watch, Side::left), 1);
  watch.on_status(off, 1);
  EXPECT_EQ(where(watch, 1), "none");

  DeviceTracker buds;
  buds.on_imu(imu(DeviceKind::earbuds, Side::right), 0);
  EXPECT_EQ(where(buds, 0), "h");
  StatusPacket gone = status(DeviceKind::earbuds, Side::right);
  gone.connected = false;
  buds.on_status(gone, 0);
  EXPECT_EQ(where(buds, 0), "none");
}

TEST(DeviceTracker, ThePhoneIsPlacedByItsScreenProximityAndCall) {
  const auto phone = [](std::optional<bool> screen, std::optional<bool> near, std::optional<bool> call, bool buds) {
    DeviceTracker t;
    t.on_imu(imu(DeviceKind::phone, Side::right), 0);
    if (buds) t.on_imu(imu(DeviceKind::earbuds, Side::left), 0);
    if (screen || near || call) {
      StatusPacket s = status(DeviceKind::phone, Side::right);
      s.screen_on = screen;
      s.proximity_near = near;
      s.in_call = call;
      t.on_status(s, 0);
    }
    return t.locate(0);
  };
  EXPECT_EQ(phone({}, {}, {}, false).locations.name(), "rp");          // no status: its pocket
  EXPECT_EQ(phone(true, false, {}, false).locations.name(), "rw");     // screen on: its hand
  EXPECT_EQ(phone(false, true, {}, false).locations.name(), "rp");     // screen off, near: pocket
  EXPECT_EQ(phone(false, false, {}, false).locations.name(), "none");  // screen off, far: on a table
  EXPECT_EQ(phone(false, true, true, false).locations.name(), "h");    // at the ear in a call
  // A call with earbuds in goes through them: they feed the head, the phone is where its status says.
  const TrackingResult b = phone(false, true, true, true);
  EXPECT_EQ(b.locations.name(), "rp_h");
  EXPECT_EQ(b.feeds[static_cast<int>(Location::h)]->device, DeviceKind::earbuds);
  EXPECT_EQ(b.feeds[static_cast<int>(Location::rp)]->device, DeviceKind::phone);
}

TEST(DeviceTracker, UwbPicksThePhonesSideWhenAWatchIsWorn) {
  const auto with_uwb = [](bool screen, double uwb) {
    DeviceTracker t;
    t.on_imu(imu(DeviceKind::watch, Side::left), 0);
    t.on_imu(imu(DeviceKind::phone, Side::right), 0);  // set up for the right side
    StatusPacket s = status(DeviceKind::phone, Side::right);
    s.screen_on = screen;
    s.proximity_near = !screen;
    s.uwb_m = uwb;
    t.on_status(s, 0);
    return t.locate(0);
  };
  EXPECT_EQ(with_uwb(false, 0.20).locations.name(), "lw_lp");  // the watch side's pocket
  EXPECT_EQ(with_uwb(false, 0.40).locations.name(), "lw_rp");  // the other pocket
  EXPECT_EQ(with_uwb(false, 0.60).locations.name(), "lw_rp");  // arms away: no evidence, the setup's
  EXPECT_EQ(with_uwb(true, 0.50).locations.name(), "lw_rw");   // held in the other hand
  // Held in the watch's hand: one location, fed by the watch (strapped to the wrist).
  const TrackingResult same = with_uwb(true, 0.10);
  EXPECT_EQ(same.locations.name(), "lw");
  EXPECT_EQ(same.arrangement.phone, Phone::left_hand);
  EXPECT_EQ(same.feeds[static_cast<int>(Location::lw)]->device, DeviceKind::watch);
  // Far from both pockets (arms out): no evidence, the side last decided stays.
  {
    DeviceTracker t;
    double streamed = 0;  // the devices stream IMU at 10 Hz between the readings
    const auto at = [&](double uwb, double now) {
      for (; streamed < now; streamed += 0.1) {
        t.on_imu(imu(DeviceKind::watch, Side::left), streamed);
        t.on_imu(imu(DeviceKind::phone, Side::right), streamed);
      }
      phone_reading(t, now, uwb);
      return where(t, now);
    };
    EXPECT_EQ(at(0.20, 0), "lw_lp");
    EXPECT_EQ(at(0.70, 3.5), "lw_lp");  // 0.70 says nothing: the evidence of this stay holds
    at(0.40, 7);                        // near the other pocket: the faded 0.20 gives way
    EXPECT_EQ(at(0.40, 7.5), "lw_rp");
  }
  // Without a worn watch the distance means nothing: the setup's side.
  DeviceTracker t;
  t.on_imu(imu(DeviceKind::phone, Side::right), 0);
  StatusPacket s = status(DeviceKind::phone, Side::right);
  s.uwb_m = 0.1;
  t.on_status(s, 0);
  EXPECT_EQ(where(t, 0), "rp");
}

// The pocket side from a walk's readings, one every 0.5 s (UWB at 2 Hz), the watch on the left wrist,
// the phone's app set up for the right: the swinging wrist's distances to its own pocket, then the other
// pocket's steady ones (the phone moved across without leaving the pocket state), then leaving the
// pocket, which forgets the stay.
TEST(DeviceTracker, PocketSideFollowsTheEvidenceOfTheWholeStay) {
  DeviceTracker t;
  double now = 0;
  std::string last;
  const auto reading = [&](double uwb, bool screen = false) {
    phone_reading(t, now, uwb, screen);
    last = where(t, now);
    now += 0.5;
  };
  const double own[] = {0.45, 0.22, 0.36, 0.19, 0.41, 0.24, 0.33, 0.20};    // mean 0.30, wide
  const double other[] = {0.37, 0.40, 0.36, 0.41, 0.38, 0.39, 0.37, 0.40};  // mean 0.385, steady
  for (const double d : own) reading(d);
  EXPECT_EQ(last, "lw_lp");
  // Squatting (≥ 0.5 m from either pocket) for 10 s: no evidence, the decision holds.
  for (int k = 0; k < 20; ++k) reading(0.6 + 0.01 * (k % 5));
  EXPECT_EQ(last, "lw_lp");
  // Moved to the other pocket: followed within the other walk's readings.
  int flipped_after = -1;
  for (int k = 0; k < 24; ++k) {
    reading(other[k % 8]);
    if (flipped_after < 0 && last == "lw_rp") flipped_after = k + 1;
  }
  EXPECT_GT(flipped_after, 0);
  EXPECT_LE(flipped_after, 12);  // ≤ 6 s
  EXPECT_EQ(last, "lw_rp");
  // Each reading's weight is its share of 0.5 s: ten readings 0.05 s apart count as one.
  DeviceTracker fast;
  for (int k = 0; k < 10; ++k)
    phone_reading(fast, 0.05 * k, k == 0 ? 0.20 : 0.40);  // one close reading, then nine others in 0.5 s
  EXPECT_EQ(where(fast, 0.45), "lw_lp");  // the close one (+1.5) outweighs 0.9 of a far one (−0.7 each)
  // Out of the pocket (screen on), back in: the stay starts without evidence, the setup's side.
  reading(0.40, true);
  reading(0.60);
  EXPECT_EQ(last, "lw_rp");
  for (const double d : own) reading(d);
  EXPECT_EQ(last, "lw_lp");
  reading(0.30, true);
  reading(0.60);
  EXPECT_EQ(last, "lw_rp");  // the setup's (right), not the stay before's
}

// The evidence is of one pocket stay: a call at the ear, a phone gone quiet past the timeout, and
// readings while the watch is off the wrist do not carry over or count.
TEST(DeviceTracker, PocketEvidenceIsOfOneStayWithTheWatchWorn) {
  const auto run = [](const std::function<void(DeviceTracker&, double&)>& between) {
    DeviceTracker t;
    double now = 0;
    const auto reading = [&](double uwb) {
      phone_reading(t, now, uwb);
      now += 0.5;
    };
    for (int k = 0; k < 6; ++k) reading(0.20);  // the watch side's pocket, decided
    between(t, now);
    reading(0.60);  // no evidence: the side now is whatever the stay before left
    return where(t, now - 0.5);
  };
  EXPECT_EQ(run([](DeviceTracker&, double&) {}), "lw_lp");  // the same stay: kept
  EXPECT_EQ(run([](DeviceTracker& t, double& now) {         // a call at the ear in between
              StatusPacket s = status(DeviceKind::phone, Side::right);
              s.in_call = true;
              s.proximity_near = true;
              t.on_imu(imu(DeviceKind::watch, Side::left), now);
              t.on_imu(imu(DeviceKind::phone, Side::right), now);
              t.on_status(s, now);
              EXPECT_EQ(where(t, now), "lw_h");
              s.in_call = false;
              now += 0.5;
              t.on_status(s, now);
            }),
            "lw_rp");
  EXPECT_EQ(run([](DeviceTracker&, double& now) { now += 2; }), "lw_rp");  // the phone went quiet for 2 s
  // The watch off the wrist: its readings add nothing (the decided side stays).
  DeviceTracker t;
  double now = 0;
  StatusPacket off = status(DeviceKind::watch, Side::left);
  off.moving = false;
  for (int k = 0; k < 6; ++k, now += 0.5) {
    if (k == 0) t.on_status(off, now);
    phone_reading(t, now, 0.20);
  }
  StatusPacket on = status(DeviceKind::watch, Side::left);
  on.moving = true;
  t.on_status(on, now);
  t.on_imu(imu(DeviceKind::watch, Side::left), now);
  t.on_imu(imu(DeviceKind::phone, Side::right), now);
  EXPECT_EQ(where(t, now), "lw_rp");  // worn again, but nothing counted while it was off: the setup's
}

TEST(DeviceTracker, StatusFieldsPersistAndExtraDevicesAreIgnored) {
  DeviceTracker t;
  t.on_imu(imu(DeviceKind::phone, Side::left), 0);
  StatusPacket a = status(DeviceKind::phone, Side::left);
  a.screen_on = true;
  t.on_status(a, 0);
  t.on_status(status(DeviceKind::phone, Side::left), 0.1);  // a keep-alive changes nothing
  EXPECT_EQ(where(t, 0.1), "lw");
  t.on_imu(imu(DeviceKind::phone, Side::right), 0.2);  // a second phone
  EXPECT_EQ(t.ignored_devices(), 1);
  EXPECT_EQ(where(t, 0.2), "lw");
}

TEST(DeviceTracker, OneFlickeringProximityReadingDoesNotMoveThePhone) {
  DeviceTracker t;  // proximity_settle_s = 0.3
  const auto report = [&](bool near, double now) {
    t.on_imu(imu(DeviceKind::phone, Side::right), now);
    StatusPacket s = status(DeviceKind::phone, Side::right);
    s.screen_on = false;
    s.proximity_near = near;
    t.on_status(s, now);
  };
  report(true, 0);  // the first reading counts at once: in its pocket
  EXPECT_EQ(where(t, 0), "rp");
  report(false, 0.5);  // one "far": a flicker, not yet a table
  EXPECT_EQ(where(t, 0.5), "rp");
  report(true, 1.0);  // back to near: the flicker is forgotten
  report(false, 1.5);
  EXPECT_EQ(where(t, 1.5), "rp");
  report(false, 1.6);  // repeated too soon (< 0.3 s): still pending
  EXPECT_EQ(where(t, 1.6), "rp");
  report(false, 2.0);  // repeated 0.5 s on: settled, the phone left the body
  EXPECT_EQ(where(t, 2.0), "none");
}

// Every state the rules can reach is one of the model's 24 location combinations.
TEST(DeviceTracker, EveryOutcomeIsASupportedCombination) {
  const std::vector<LocationSet> supported = supported_combinations();
  int outcomes = 0;
  for (int mask = 0; mask < 8; ++mask)
    for (int screen = 0; screen < 3; ++screen)
      for (int near = 0; near < 3; ++near)
        for (int call = 0; call < 2; ++call)
          for (const double uwb : {-1.0, 0.1, 0.35, 0.8})
            for (int moving = 0; moving < 2; ++moving) {
              DeviceTracker t;
              if (mask & 1) t.on_imu(imu(DeviceKind::phone, Side::right), 0);
              if (mask & 2) t.on_imu(imu(DeviceKind::watch, Side::left), 0);
              if (mask & 4) t.on_imu(imu(DeviceKind::earbuds, Side::left), 0);
              StatusPacket s = status(DeviceKind::phone, Side::right);
              if (screen) s.screen_on = screen == 2;
              if (near) s.proximity_near = near == 2;
              s.in_call = call == 1;
              if (uwb >= 0) s.uwb_m = uwb;
              if (mask & 1) t.on_status(s, 0);
              StatusPacket w = status(DeviceKind::watch, Side::left);
              w.moving = moving == 1;
              if (mask & 2) t.on_status(w, 0);
              const LocationSet l = t.locate(0).locations;
              if (l.bits == 0) continue;  // nothing on the body: no pose to estimate
              ++outcomes;
              EXPECT_NE(std::find(supported.begin(), supported.end(), l), supported.end()) << l.name();
            }
  EXPECT_GT(outcomes, 500);
}

}  // namespace
}  // namespace imuposer
