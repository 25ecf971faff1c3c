#include "imuposer/live/device_tracker.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace imuposer {

DeviceTracker::DeviceTracker(TrackingOptions options) : o_(options) {
  if (!o_.imu_fallback) return;
  try {
    placement_ = std::make_shared<PlacementTracker>(shipped_placement_model());
  } catch (const std::runtime_error&) {
    // A build without the placement model: phones without status go to their pocket.
  }
}

void DeviceTracker::set_phone_world_up(const Eigen::Vector3d& up) {
  if (placement_) placement_->set_world_up(up);
}

DeviceTracker::Device* DeviceTracker::device_for(DeviceKind kind, Side side) {
  Device& d = devices_[static_cast<int>(kind)];
  if (!d.known) {
    d.known = true;
    d.side = side;
  }
  if (d.side != side) {
    ++ignored_;
    return nullptr;
  }
  return &d;
}

void DeviceTracker::on_imu(const ImuPacket& p, double now) {
  Device* d = device_for(p.device, p.side);
  if (!d) return;
  if (p.device == DeviceKind::phone && now - d->last_imu > o_.timeout_s) d->pocket_evidence = 0;  // it was gone
  d->last_imu = now;
  if (p.device == DeviceKind::phone && placement_ && !d->status_seen)
    placement_->add({p.sensor_time, p.orientation, p.acceleration});
}

void DeviceTracker::on_status(const StatusPacket& s, double now) {
  Device* d = device_for(s.device, s.side);
  if (!d) return;
  d->status_seen = true;
  StatusPacket& m = d->status;
  const auto keep = [](auto& into, const auto& from) {
    if (from) into = from;
  };
  keep(m.unix_time, s.unix_time);
  keep(m.screen_on, s.screen_on);
  if (s.proximity_near) {
    if (!m.proximity_near || *s.proximity_near == *m.proximity_near || o_.proximity_settle_s <= 0) {
      m.proximity_near = s.proximity_near;  // the first reading, the settled one again, or no debouncing
      d->proximity_pending.reset();
    } else if (d->proximity_pending == s.proximity_near) {
      if (now - d->pending_since >= o_.proximity_settle_s) {
        m.proximity_near = s.proximity_near;
        d->proximity_pending.reset();
      }
    } else {
      d->proximity_pending = s.proximity_near;
      d->pending_since = now;
    }
  }
  keep(m.in_call, s.in_call);
  keep(m.connected, s.connected);
  keep(m.moving, s.moving);
  keep(m.uwb_m, s.uwb_m);
  double weight = 0, fade = 1;  // this reading's share of an independent one; the old evidence's
  if (s.uwb_m) {
    weight = std::clamp((now - d->last_uwb) / o_.uwb_correlation_s, 0.0, 1.0);
    fade = std::exp(-std::max(0.0, now - d->last_uwb) / o_.pocket_evidence_fade_s);
    d->last_uwb = now;
    d->uwb.emplace_back(now, *s.uwb_m);
    while (d->uwb.size() > 1 && (d->uwb.front().first < now - o_.uwb_window_s || d->uwb.size() > 256))
      d->uwb.pop_front();
  }
  if (s.device != DeviceKind::phone) return;
  // In a pocket by locate's rules, each reading taken with the watch worn adds its evidence; out of
  // it (or disconnected), the evidence starts again.
  if (phone_place(now) != PhonePlace::pocket)
    d->pocket_evidence = 0;
  else if (s.uwb_m && watch_worn(now))
    d->pocket_evidence = std::clamp(fade * d->pocket_evidence + weight * pocket_side_evidence(*s.uwb_m),
                                    -o_.pocket_evidence_max, o_.pocket_evidence_max);
}

double DeviceTracker::pocket_side_evidence(double r) const {
  if (!(r <= o_.pocket_uwb_far_m)) return 0;  // NaN included
  const auto log_density = [&](double mean, double sd) {
    const double var = sd * sd + o_.uwb_sigma_m * o_.uwb_sigma_m;
    return -0.5 * (r - mean) * (r - mean) / var - 0.5 * std::log(var);
  };
  const double llr = log_density(o_.pocket_uwb_own_m, o_.pocket_uwb_own_sd_m) -
                     log_density(o_.pocket_uwb_other_m, o_.pocket_uwb_other_sd_m);
  return std::clamp(llr, -o_.pocket_reading_max, o_.pocket_reading_max);
}

bool DeviceTracker::present(DeviceKind kind, double now) const {
  const Device& d = devices_[static_cast<int>(kind)];
  return d.known && now - d.last_imu <= o_.timeout_s && d.status.connected.value_or(true);
}

bool DeviceTracker::watch_worn(double now) const {
  return present(DeviceKind::watch, now) && devices_[static_cast<int>(DeviceKind::watch)].status.moving.value_or(true);
}

DeviceTracker::PhonePlace DeviceTracker::phone_place(double now) const {
  if (!present(DeviceKind::phone, now)) return PhonePlace::none;
  const Device& phone = devices_[static_cast<int>(DeviceKind::phone)];
  if (!phone.status_seen)  // a pocket, unless its motion says a hand
    return placement_ && placement_->in_hand().value_or(false) ? PhonePlace::hand : PhonePlace::pocket;
  const StatusPacket& s = phone.status;
  if (s.in_call.value_or(false) && s.proximity_near.value_or(false) && !present(DeviceKind::earbuds, now))
    return PhonePlace::head;
  if (s.screen_on.value_or(false)) return PhonePlace::hand;
  if (s.proximity_near.value_or(false)) return PhonePlace::pocket;
  if (s.screen_on.has_value() || s.proximity_near.has_value()) return PhonePlace::none;  // off, nothing near
  return PhonePlace::pocket;
}

TrackingResult DeviceTracker::locate(double now) const {
  const Device& phone = devices_[static_cast<int>(DeviceKind::phone)];
  const Device& watch = devices_[static_cast<int>(DeviceKind::watch)];
  const Device& earbuds = devices_[static_cast<int>(DeviceKind::earbuds)];
  TrackingResult r;
  const bool buds = present(DeviceKind::earbuds, now);
  if (buds) r.arrangement.earbuds = Earbuds::head;
  const bool worn = watch_worn(now);
  if (worn) r.arrangement.watch = watch.side == Side::left ? Watch::left_wrist : Watch::right_wrist;
  const PhonePlace where = phone_place(now);
  if (where != PhonePlace::none) {
    using enum PhonePlace;
    Side side = phone.side;
    const Side other = watch.side == Side::left ? Side::right : Side::left;
    if (worn && where == hand) {
      std::vector<double> recent;
      for (const auto& [t, m] : phone.uwb)
        if (t >= now - o_.uwb_window_s) recent.push_back(m);
      if (!recent.empty()) {
        std::nth_element(recent.begin(), recent.begin() + recent.size() / 2, recent.end());
        side = recent[recent.size() / 2] <= o_.hand_uwb_m ? watch.side : other;  // the median
      }
    }
    if (worn && where == pocket && phone.pocket_evidence != 0) side = phone.pocket_evidence > 0 ? watch.side : other;
    const bool left = side == Side::left;
    if (where == head) r.arrangement.phone = Phone::head;
    if (where == hand) r.arrangement.phone = left ? Phone::left_hand : Phone::right_hand;
    if (where == pocket) r.arrangement.phone = left ? Phone::left_pocket : Phone::right_pocket;
  }
  r.locations = r.arrangement.locations();
  // Feeds: the phone first, then the watch and earbuds, which take over a location they share. Where the
  // phone is comes from the device model itself (an arrangement of the phone alone).
  const auto feed = [&](Location l, DeviceKind k, Side side) { r.feeds[static_cast<int>(l)] = DeviceSlot{k, side}; };
  const LocationSet phone_at = Arrangement{r.arrangement.phone, Watch::none, Earbuds::none}.locations();
  for (int l = 0; l < kLocationCount; ++l)
    if (phone_at.has(static_cast<Location>(l))) feed(static_cast<Location>(l), DeviceKind::phone, phone.side);
  if (r.arrangement.watch != Watch::none)
    feed(watch.side == Side::left ? Location::lw : Location::rw, DeviceKind::watch, watch.side);
  if (buds) feed(Location::h, DeviceKind::earbuds, earbuds.side);
  return r;
}

}  // namespace imuposer
