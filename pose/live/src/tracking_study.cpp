#include "imuposer/live/tracking_study.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "imuposer/core/error.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/live/packet.h"
#include "imuposer/live/placement_classifier.h"

namespace imuposer {

std::vector<Arrangement> study_arrangements() {
  using P = Phone;
  using W = Watch;
  using E = Earbuds;
  return {{P::right_pocket, W::none, E::none},
          {P::right_hand, W::none, E::none},
          {P::head, W::none, E::none},
          {P::none, W::left_wrist, E::none},
          {P::none, W::none, E::head},
          {P::right_pocket, W::left_wrist, E::none},
          {P::right_hand, W::left_wrist, E::none},
          {P::left_pocket, W::left_wrist, E::none},
          {P::left_hand, W::left_wrist, E::none},
          {P::right_pocket, W::none, E::head},
          {P::right_hand, W::none, E::head},
          {P::none, W::left_wrist, E::head},
          {P::right_pocket, W::left_wrist, E::head},
          {P::right_hand, W::left_wrist, E::head},
          {P::left_pocket, W::left_wrist, E::head}};
}

void DeviceScore::add(const std::string& truth, const std::string& tracked, bool worn) {
  const bool ok = truth == tracked;
  ++ticks;
  correct += ok;
  if (worn) {
    ++worn_ticks;
    worn_correct += ok;
  }
  ++confusion[truth][tracked];
}

namespace {

constexpr double kTick = 1.0 / 25;
constexpr Side kPhoneSetup = Side::right;  // the app's side: the right pocket and hand
constexpr Side kWatchSide = Side::left;

struct Trial {
  std::string name;
  ImuSequence imu;  // at imu_rate (its sites' positions give the UWB distance)
  double seconds = 0;
};

// A clip played forwards, backwards, forwards… until `seconds` (continuous orientations, unlike a loop
// that jumps back to its start), the horizontal translation held at the first frame's (so the turning
// points do not reverse a walking speed in one frame). Clips already that long are returned as they are.
Motion ping_pong(const Motion& clip, double seconds) {
  if (clip.seconds() >= seconds || clip.frame_count() < 2) return clip;
  Motion m = clip;
  m.frames.clear();
  const int n = clip.frame_count();
  for (long k = 0; static_cast<double>(k) / clip.fps <= seconds; ++k) {
    const long period = 2L * (n - 1), r = k % period;
    Pose p = clip.frames[r < n ? r : period - r];
    p.translation.x() = clip.frames[0].translation.x();
    p.translation.z() = clip.frames[0].translation.z();
    m.frames.push_back(std::move(p));
  }
  return m;
}

Trial make_trial(const BodyModel& body, const std::string& name, const Motion& clip, double rate, double seconds) {
  const Motion motion = ping_pong(clip, seconds);
  Trial t;
  t.name = name;
  t.imu = synthesize_imus(body, motion, rate);
  t.seconds = (t.imu.frame_count() - 1) / rate;
  return t;
}

// The location a device at `place` (its enum's value, not none) feeds, from the device model itself.
int location_of(int kind, int place) {
  const Arrangement a{kind == 0 ? static_cast<Phone>(place) : Phone::none,
                      kind == 1 ? static_cast<Watch>(place) : Watch::none,
                      kind == 2 ? static_cast<Earbuds>(place) : Earbuds::none};
  const LocationSet s = a.locations();
  for (int l = 0; l < kLocationCount; ++l)
    if (s.has(static_cast<Location>(l))) return l;
  throw std::logic_error("a device place with no location");
}

// One device's place over a change window: `before` until `at`, `after` from then; the place its status
// shows (the phone's screen) changes at `shown_at` ≥ at.
struct Change {
  int before = 0, after = 0;  // place as the enum's value (0: none)
  double at = 0, shown_at = 0;
};

}  // namespace

StudyResult run_tracking_study(const BodyModel& body, const std::vector<std::pair<std::string, Motion>>& trial_motions,
                               const StudyOptions& o) {
  if (trial_motions.empty()) throw InputError("the tracking study needs at least one trial motion");
  if (!(o.imu_rate >= 25 && o.imu_rate <= 1000)) throw InputError("the study's IMU rate must be in 25–1000 Hz");
  std::vector<Trial> trials;
  for (const auto& [name, motion] : trial_motions) {
    if (motion.seconds() < 1) throw InputError(name + ": a trial must last at least 1 s");
    trials.push_back(make_trial(body, name, motion, o.imu_rate, o.trial_s));
  }
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<Arrangement> order = study_arrangements();
  std::shuffle(order.begin(), order.end(), rng);

  StudyResult result;
  for (const Trial& t : trials) result.trials.push_back(t.name);
  result.by_trial.resize(trials.size());
  // The timeline: per combination a change window, then its trials.
  struct Segment {
    double start, end;
    int combination, trial;  // trial −1: the change window
  };
  std::vector<Segment> segments;
  double t0 = 0;
  for (int c = 0; c < static_cast<int>(order.size()); ++c) {
    segments.push_back({t0, t0 + o.change_s, c, -1});
    t0 += o.change_s;
    for (int k = 0; k < static_cast<int>(trials.size()); ++k) {
      segments.push_back({t0, t0 + trials[k].seconds, c, k});
      t0 += trials[k].seconds;
    }
    result.combinations.push_back({order[c], {}});
  }
  result.seconds = t0;
  // Per combination and device (DeviceKind order) its change into that combination.
  const auto place = [](const Arrangement& a, int kind) {
    return kind == 0 ? static_cast<int>(a.phone) : kind == 1 ? static_cast<int>(a.watch) : static_cast<int>(a.earbuds);
  };
  std::vector<std::array<Change, kDeviceKinds>> changes(order.size());
  std::vector<Eigen::Matrix3d> mounts;  // how the phone sits in each combination (placement_classifier.h)
  for (std::size_t c = 0; c < order.size(); ++c)
    for (int k = 0; k < kDeviceKinds; ++k) {
      Change& ch = changes[c][k];
      ch.before = c == 0 ? 0 : place(order[c - 1], k);
      ch.after = place(order[c], k);
      const double start = segments[c * (trials.size() + 1)].start;
      const bool moves = ch.before != 0 && ch.after != 0;
      ch.at = start + u(rng) * o.change_s * (moves ? 2.0 / 3 : 0.5);
      ch.shown_at = ch.at + u(rng) * o.screen_delay_max_s;
      if (k == 0)
        mounts.push_back(
            random_phone_mount(order[c].phone == Phone::left_hand || order[c].phone == Phone::right_hand, rng));
    }

  DeviceTracker tracker(o.tracking);
  const auto feed = [&](const std::string& datagram, double now) {
    ++result.datagrams;
    const ParseResult r = parse_packet(datagram);
    if (!r.packet) throw std::logic_error("the study wrote a datagram it cannot read: " + datagram);
    if (r.packet->kind == Packet::Kind::imu) tracker.on_imu(r.packet->imu, now);
    if (r.packet->kind == Packet::Kind::status) tracker.on_status(r.packet->status, now);
  };
  std::array<double, kDeviceKinds> next_status;
  for (double& n : next_status) n = u(rng) * o.status_period_s;
  double next_uwb = 0;
  std::array<bool, kDeviceKinds> was_on{};
  const DeviceKind kinds[kDeviceKinds] = {DeviceKind::phone, DeviceKind::watch, DeviceKind::earbuds};
  const Side sides[kDeviceKinds] = {kPhoneSetup, kWatchSide, Side::left};
  std::size_t s = 0;
  double next_tick = 0;
  const double dt = 1 / o.imu_rate;
  for (long step = 0;; ++step) {
    const double t = step * dt;
    // Score the ticks up to now against the truth, with what has arrived.
    while (next_tick < t && next_tick < result.seconds) {
      std::size_t g = 0;
      while (g + 1 < segments.size() && segments[g].end <= next_tick) ++g;
      if (segments[g].trial >= 0) {
        const Arrangement truth = order[segments[g].combination];
        const Arrangement got = tracker.locate(next_tick).arrangement;
        const std::string names[2][kDeviceKinds] = {
            {phone_place_name(truth.phone), watch_place_name(truth.watch), earbuds_place_name(truth.earbuds)},
            {phone_place_name(got.phone), watch_place_name(got.watch), earbuds_place_name(got.earbuds)}};
        for (int k = 0; k < kDeviceKinds; ++k) {
          const bool worn = place(truth, k) != 0;
          result.devices[k].add(names[0][k], names[1][k], worn);
          result.combinations[segments[g].combination].devices[k].add(names[0][k], names[1][k], worn);
          result.by_trial[segments[g].trial][k].add(names[0][k], names[1][k], worn);
        }
      }
      next_tick += kTick;
    }
    if (t >= result.seconds) break;
    while (s + 1 < segments.size() && segments[s].end <= t) ++s;
    const Segment& seg = segments[s];
    const int c = seg.combination;
    // The IMU frame: the trial's, or in a change window the first trial's, looped.
    const Trial& trial = trials[seg.trial >= 0 ? seg.trial : 0];
    const int frame = static_cast<int>(std::lround((t - seg.start) * o.imu_rate)) % trial.imu.frame_count();
    std::array<int, kDeviceKinds> where{}, shown{};
    for (int k = 0; k < kDeviceKinds; ++k) {
      const Change& ch = changes[c][k];
      where[k] = seg.trial >= 0 || t >= ch.at ? ch.after : ch.before;
      shown[k] = t >= ch.shown_at ? ch.after : ch.before;  // a late screen event may reach into a trial
    }
    const bool watch_on = where[1] != 0;
    for (int k = 0; k < kDeviceKinds; ++k) {
      const bool on = where[k] != 0;
      if (!on) {
        if (was_on[k] && k > 0 && o.status) {  // the watch or earbuds taken off: their app says so
          StatusPacket off;
          off.device = kinds[k];
          off.side = sides[k];
          off.connected = false;
          feed(status_datagram(off), t);
        }
        was_on[k] = false;
        continue;
      }
      was_on[k] = true;
      const int l = location_of(k, where[k]);
      ImuPacket p;
      p.device = kinds[k];
      p.side = sides[k];
      p.sensor_time = t;
      p.unix_time = 1.7e9 + t;
      if (k == 0) {  // as a phone reports: its mount, a Z-up world
        const PlacementSample v = virtual_phone_sample(trial.imu, frame, l, mounts[c], t);
        p.orientation = v.orientation;
        p.acceleration = v.acceleration;
      } else {
        p.orientation = Eigen::Quaterniond(os_world_from_model_world() * trial.imu.orientation[frame][l]).normalized();
        p.acceleration = trial.imu.orientation[frame][l].transpose() * trial.imu.acceleration[frame][l];
      }
      if (kinds[k] == DeviceKind::earbuds) phone_to_earbuds_axes(p);
      feed(imu_datagram(p), t);
      if (k == 0 && o.status && watch_on && t >= next_uwb) {  // the ranging, in its own status messages
        next_uwb += o.uwb_period_s * std::ceil((t - next_uwb) / o.uwb_period_s + 1e-9);
        const int w = location_of(1, where[1]);
        StatusPacket r;
        r.device = kinds[0];
        r.side = sides[0];
        r.uwb_m = std::max(
            0.0, (trial.imu.position[frame][w] - trial.imu.position[frame][l]).norm() + o.uwb_sigma_m * gauss(rng));
        feed(status_datagram(r), t);
      }
      if (!o.status || t < next_status[k]) continue;
      next_status[k] += o.status_period_s * std::ceil((t - next_status[k]) / o.status_period_s + 1e-9);
      StatusPacket st;
      st.device = kinds[k];
      st.side = sides[k];
      st.connected = true;
      if (k == 1) st.moving = true;
      if (k == 0) {
        const Phone physical = static_cast<Phone>(where[0]), displayed = static_cast<Phone>(shown[0]);
        const bool hand = displayed == Phone::left_hand || displayed == Phone::right_hand;
        bool near = physical != Phone::left_hand && physical != Phone::right_hand;  // pocket or ear
        if (u(rng) < o.proximity_flicker) near = !near;
        st.screen_on = hand;
        st.proximity_near = near;
        st.in_call = physical == Phone::head;
        st.connected.reset();
      }
      feed(status_datagram(st), t);
    }
  }
  return result;
}

}  // namespace imuposer
