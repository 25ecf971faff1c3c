// `imuposer live replay --motion M.npz --combo lw_rp --to HOST:PORT [--rate 100] [--duration S] [--loss P]
//                       [--duplicate P] [--reorder P] [--delay-ms D] [--jitter-ms J] [--leave LOC@S]
//                       [--join LOC@S] [--phone-at-head] [--uwb-period S] [--uwb-noise M] [--seed N] [--body FILE]`
// Streams the virtual devices of a motion to a live instance as the apps would: one IMU datagram per
// device and sample (virtual IMUs on the body, --rate Hz, device axes along the bone, acceleration in the
// device frame, the earbuds in their own axes), a status message per phone every 0.5 s (screen on in a
// hand; off and near in a pocket; off, near and in a call at the ear), and, with a watch and a phone,
// the phone's UWB range to the watch every --uwb-period s (the sites' distance on the body, plus
// Gaussian error --uwb-noise m), in real time on the devices' own sensor clock. Devices for the
// combination: a wrist → the watch on it (a second wrist: the phone in that hand), a pocket → the phone,
// the head → the earbuds (--phone-at-head: the phone, in a call). Impairments are drawn from --seed: loss, duplication,
// reordering (a datagram held back behind the next), delay plus uniform jitter; --leave/--join stop or start the device
// at a location. The motion repeats until --duration (default: its length once).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <optional>
#include <queue>
#include <random>
#include <sstream>
#include <sys/socket.h>
#include <thread>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "endpoint.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/live/packet.h"
#include "imuposer/motion/heading.h"

namespace imuposer::cli {

namespace {

struct Device {
  Location location;
  DeviceKind kind;
  Side side;
  std::optional<StatusPacket> status;  // phones: what their status messages say
  double leave = 1e300, join = -1;
};

std::vector<Device> devices_for(LocationSet set, const std::string& combo, bool phone_at_head) {
  std::vector<Device> out;
  bool watch = false, phone = false;
  for (int l = 0; l < kLocationCount; ++l) {
    const Location loc = static_cast<Location>(l);
    if (!set.has(loc)) continue;
    const Side side = (loc == Location::lw || loc == Location::lp) ? Side::left : Side::right;
    if (loc == Location::h && !phone_at_head) {
      out.push_back({loc, DeviceKind::earbuds, Side::left, {}});
    } else if ((loc == Location::lw || loc == Location::rw) && !watch) {
      watch = true;
      out.push_back({loc, DeviceKind::watch, side, {}});
    } else {
      if (phone)
        throw InputError("--combo " + combo + ": needs two phones (one phone, one watch and earbuds here" +
                         (phone_at_head ? "; --phone-at-head makes the head's device the phone)" : ")"));
      phone = true;
      StatusPacket st;
      st.device = DeviceKind::phone;
      st.side = loc == Location::h ? Side::right : side;  // at the ear: the phone the right hand holds there
      const bool hand = loc == Location::lw || loc == Location::rw;
      st.screen_on = hand;
      st.proximity_near = !hand;
      st.in_call = loc == Location::h;
      out.push_back({loc, DeviceKind::phone, st.side, st});
    }
  }
  if (phone_at_head && !set.has(Location::h))
    throw InputError("--phone-at-head: --combo " + combo + " has no device at the head (h)");
  return out;
}

// "lw@3.5" → location and seconds.
std::pair<Location, double> parse_at(const std::string& text, const std::string& flag) {
  const std::size_t at = text.find('@');
  try {
    if (at == std::string::npos) throw std::invalid_argument(text);
    const LocationSet s = parse_location_set(text.substr(0, at));
    if (s.size() != 1) throw std::invalid_argument(text);
    int l = 0;
    while (!s.has(static_cast<Location>(l))) ++l;
    const std::optional<double> t = parse_finite(text.substr(at + 1));
    if (!t || *t < 0) throw std::invalid_argument(text);
    return {static_cast<Location>(l), *t};
  } catch (const std::exception&) {
    throw CLI::ValidationError(flag, text + ": expected LOCATION@SECONDS, seconds ≥ 0 (e.g. lw@3.5)");
  }
}

}  // namespace

void add_live_replay(CLI::App& live) {
  auto* cmd = add_command(live, "live replay");
  struct Args {
    std::string motion, combo, to, body;
    std::vector<std::string> leave, join;
    double rate = 100, duration = 0, loss = 0, duplicate = 0, reorder = 0, delay_ms = 0, jitter_ms = 0;
    double uwb_period = 0.5, uwb_noise = 0.08;
    bool phone_at_head = false;
    unsigned long long seed = 0;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--motion", a->motion, "The motion the devices follow (AMASS-schema .npz)")->required();
  cmd->add_option("--combo", a->combo, "Where devices are: lw_rp, h, … (see `imuposer combos`)")
      ->required()
      ->check(combination_check());
  cmd->add_option("--to", a->to, "The live instance: HOST:PORT")->required();
  cmd->add_option("--rate", a->rate, "Samples per second per device")->default_val(100)->check(finite_range(1, 1000));
  cmd->add_option("--duration", a->duration, "Seconds to stream (the motion repeats; 0: once), at most a day")
      ->default_val(0)
      ->check(finite_range(0, 86400));
  cmd->add_option("--loss", a->loss, "Share of datagrams dropped, [0, 1)")->default_val(0)->check(finite_range(0, 1));
  cmd->add_option("--duplicate", a->duplicate, "Share of datagrams sent twice, [0, 1)")
      ->default_val(0)
      ->check(finite_range(0, 1));
  cmd->add_option("--reorder", a->reorder, "Share of datagrams held back behind the next, [0, 1)")
      ->default_val(0)
      ->check(finite_range(0, 1));
  cmd->add_option("--delay-ms", a->delay_ms, "Network delay, at most 60,000")
      ->default_val(0)
      ->check(finite_range(0, 60000));
  cmd->add_option("--jitter-ms", a->jitter_ms, "Uniform extra delay, 0 to this, at most 60,000")
      ->default_val(0)
      ->check(finite_range(0, 60000));
  cmd->add_option("--leave", a->leave, "LOCATION@SECONDS: that device stops (e.g. lw@3)");
  cmd->add_option("--join", a->join, "LOCATION@SECONDS: that device starts late");
  cmd->add_flag("--phone-at-head", a->phone_at_head, "The head's device is the phone, in a call (not the earbuds)");
  CLI::Option* uwb_option = cmd->add_option("--uwb-period", a->uwb_period,
                                            "Seconds between the phone's UWB ranges to the watch (with both; 0: none)")
                                ->default_val(0.5)
                                ->check(finite_range(0, 1e6));
  cmd->add_option("--uwb-noise", a->uwb_noise, "Gaussian error of a UWB range (m), [0, 10]")
      ->default_val(0.08)
      ->check(finite_range(0, 10));
  add_seed_option(*cmd, a->seed, "Seed of the impairments and the UWB error");
  add_body_option(*cmd, a->body);
  cmd->callback([a, uwb_option] {
    for (const auto& [v, name] :
         {std::pair{a->loss, "--loss"}, {a->duplicate, "--duplicate"}, {a->reorder, "--reorder"}})
      if (!(v < 1)) throw CLI::ValidationError(name, "must be below 1 (1 would drop or repeat every datagram)");
    const LocationSet set = parse_location_set(a->combo);
    std::vector<Device> devices = devices_for(set, a->combo, a->phone_at_head);
    for (const auto& [list, leaving] : {std::pair{&a->leave, true}, {&a->join, false}})
      for (const std::string& t : *list) {
        const auto [loc, at] = parse_at(t, leaving ? "--leave" : "--join");
        bool found = false;
        for (Device& d : devices)
          if (d.location == loc) {
            (leaving ? d.leave : d.join) = at;
            found = true;
          }
        if (!found) throw InputError(t + ": no device at " + kLocationNames[static_cast<int>(loc)] + " in " + a->combo);
      }
    const BodyModel body = load_body_or_default(a->body);
    const Motion motion = face_forward_at_start(read_amass_motion(a->motion));
    const ImuSequence imu = [&] {
      try {
        return synthesize_imus(body, motion, a->rate);
      } catch (const InputError& e) {  // "needs at least 3 frames": which file
        throw InputError(a->motion + ": " + e.what());
      }
    }();
    if (imu.frame_count() < 2) throw InputError(a->motion + ": too short to stream");
    const Endpoint to = parse_endpoint(a->to, "--to");
    const int fd = ::socket(to.addr.ss_family, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw InputError(std::string("cannot open a UDP socket (") + std::strerror(errno) + ")");
    std::mt19937_64 rng(a->seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> gauss(0, 1);
    std::mt19937_64 uwb_rng(a->seed ^
                            0x75776275776275ULL);  // its own: UWB on or off leaves the impairments as they were
    const Device* watch = nullptr;                 // the UWB pair: the phone ranges to the watch
    const Device* phone = nullptr;
    for (const Device& d : devices) {
      if (d.kind == DeviceKind::watch) watch = &d;
      if (d.kind == DeviceKind::phone) phone = &d;
    }
    const auto streaming = [](const Device& d, double t) { return t >= d.join && t < d.leave; };
    if (uwb_option->count() > 0 && a->uwb_period > 0 && !(watch && phone))  // asked for, not possible
      std::cerr << "live replay: no UWB ranges (--combo " << a->combo << " has no watch and phone pair)\n";
    if (watch && phone && a->uwb_period > 0 && a->uwb_period < 1 / a->rate)  // ranges go with samples
      std::cerr << "live replay: UWB ranges once per sample (--uwb-period " << a->uwb_period << " s is shorter than "
                << "1/--rate = " << 1 / a->rate << " s)\n";
    const double seconds = a->duration > 0 ? a->duration : (imu.frame_count() - 1) / a->rate;
    const double period = imu.frame_count() / a->rate;  // one pass; the motion repeats after it
    struct Pending {
      double at;
      long order;
      std::string bytes;
      bool operator>(const Pending& o) const { return at != o.at ? at > o.at : order > o.order; }
    };
    std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> queue;
    long order = 0, sent = 0, dropped = 0, failed = 0;
    int send_error = 0;
    std::optional<Pending> held;  // a reordered datagram: goes out after the next one
    const auto emit = [&](double t, std::string bytes) {
      if (u(rng) < a->loss) {
        ++dropped;
        return;
      }
      const double at = t + (a->delay_ms + u(rng) * a->jitter_ms) / 1000;
      const int copies = u(rng) < a->duplicate ? 2 : 1;
      for (int c = 0; c < copies; ++c) {
        Pending p{at + c * 0.001, order++, bytes};
        if (!held && u(rng) < a->reorder) {
          held = p;
          continue;
        }
        queue.push(p);
        if (held) {
          held->at = std::max(held->at, p.at) + 1e-4;
          queue.push(*held);
          held.reset();
        }
      }
    };
    const double unix0 = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    const auto start = std::chrono::steady_clock::now();
    const auto clock = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    const auto flush_until = [&](double t) {
      while (!queue.empty() && queue.top().at <= t) {
        const double wait = queue.top().at - clock();
        if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
        const std::string& b = queue.top().bytes;
        if (::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to.addr), to.len) >= 0) {
          ++sent;
        } else {
          if (!failed) send_error = errno;
          ++failed;
        }
        queue.pop();
      }
    };
    double next_status = 0, next_uwb = 0;
    for (long k = 0;; ++k) {
      const double t = k / a->rate;
      if (t > seconds) break;
      const long f = k % imu.frame_count();
      (void)period;
      for (const Device& d : devices) {
        if (!streaming(d, t)) continue;
        const int l = static_cast<int>(d.location);
        ImuPacket p;
        p.orientation = Eigen::Quaterniond(imu.orientation[f][l]).normalized();
        p.acceleration = imu.orientation[f][l].transpose() * imu.acceleration[f][l];
        if (d.kind == DeviceKind::earbuds) phone_to_earbuds_axes(p);
        p.side = d.side;
        p.device = d.kind;
        p.unix_time = unix0 + t;
        p.sensor_time = t;
        emit(t, imu_datagram(p));
        if (d.status && t >= next_status) emit(t, status_datagram(*d.status));
      }
      if (t >= next_status) next_status += 0.5;
      if (watch && phone && a->uwb_period > 0 && t >= next_uwb) {
        next_uwb += a->uwb_period;
        if (streaming(*watch, t) && streaming(*phone, t)) {
          StatusPacket r;
          r.device = DeviceKind::phone;
          r.side = phone->side;
          const auto& at = imu.position[f];
          r.uwb_m =
              std::max(0.0, (at[static_cast<int>(watch->location)] - at[static_cast<int>(phone->location)]).norm() +
                                a->uwb_noise * gauss(uwb_rng));
          emit(t, status_datagram(r));
        }
      }
      flush_until(t);
    }
    if (held) queue.push(*held);
    flush_until(1e300);
    ::close(fd);
    if (sent == 0 && failed > 0)
      throw InputError("--to " + a->to + ": no datagram could be sent (" + std::strerror(send_error) + ")");
    std::cout << "replay: " << sent << " datagrams sent, " << dropped << " dropped"
              << (failed ? ", " + std::to_string(failed) + " failed (" + std::strerror(send_error) + ")" : std::string())
              << ", over " << seconds << " s\n";
  });
}

}  // namespace imuposer::cli
