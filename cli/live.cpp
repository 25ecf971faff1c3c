// `imuposer live [--bind ADDR] [--ports 8001-8005] [--out-udp HOST:PORT] [--official-out HOST:PORT]
//                [--model FILE] [--no-refine] [--calibrate-at S] [--duration S] [--record DIR]`
// The live system: the IMUPoser apps' UDP datagrams in (any device on any of the ports; the message
// names it), a pose out every 40 ms (live_pose/live_poser.h): a JSON line per tick to --out-udp, and the
// official receiver's text format (calibrated acc/quaternions of its five device slots) to
// --official-out. Calibration (reference: stand still in the rest pose, facing forward): at
// --calibrate-at seconds, on SIGUSR1, or on a datagram "calibrate"; for devices worn at any angle, the
// two-step calibration by datagrams "calibrate lying" (devices flat, screen up, top forward) then
// "calibrate worn" (worn, the rest pose). Stops after --duration, or on
// SIGINT/SIGTERM; then prints what it counted and writes --record (packets.tsv as it goes;
// motions/live.npz and imu/live.npz at the end, for `report --motions DIR/motions --imu DIR/imu`).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <sys/resource.h>
#include <sys/socket.h>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "endpoint.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/live_pose/live_poser.h"
#include "imuposer/model/pose_model.h"
#include "live_view.h"

namespace imuposer::cli {
namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false}, g_calibrate{false};
extern "C" void on_stop(int) {
  g_stop = true;
}
extern "C" void on_calibrate(int) {
  g_calibrate = true;
}

// "8001-8005" or "8001,8003" → ports; std::invalid_argument naming what is wrong otherwise (every part
// whole digits: "18001x" or "80a1" is not a port).
std::vector<int> parse_ports(const std::string& text) {
  std::vector<int> out;
  const auto number = [&](const std::string& part) {
    int v = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (part.empty() || part.size() > 5 || ec != std::errc() || end != part.data() + part.size())
      throw std::invalid_argument(text);
    return v;
  };
  std::stringstream list(text);
  for (std::string part; std::getline(list, part, ',');) {
    const std::size_t dash = part.find('-');
    const int a = number(part.substr(0, dash));
    const int b = dash == std::string::npos ? a : number(part.substr(dash + 1));
    if (a < 1 || b > 65535 || b < a || b - a > 64) throw std::invalid_argument(text);
    for (int p = a; p <= b; ++p) out.push_back(p);
  }
  if (out.empty() || text.back() == ',') throw std::invalid_argument(text);
  return out;
}

CLI::Validator ports_check() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        try {
          parse_ports(v);
        } catch (const std::invalid_argument&) {
          return v + ": expected ports 1–65535 as A-B or A,B,… (at most 65 in a range)";
        }
        return "";
      },
      "PORTS");
}

CLI::Validator allow_check() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        try {
          parse_address_ranges(v);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return "";
      },
      "ADDR[/BITS],...");
}

// What --record writes of bad datagrams: the first kFullBad of each kind, then one a second (a flood
// of garbage must not fill the disk or cost the clock); the rest are counted in the file's last line.
constexpr long kFullBad = 20;

int bind_udp(const std::string& host, int port) {
  const Endpoint e = parse_endpoint(host + ":" + std::to_string(port), "--bind");
  const int fd = ::socket(e.addr.ss_family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw InputError("--bind " + host + ": cannot open a UDP socket (" + std::strerror(errno) + ")");
  const int one = 1;  // the kernel stamps each datagram on arrival (a datagram read after a tick keeps its time)
  ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&e.addr), e.len) != 0) {
    const int err = errno;
    ::close(fd);
    throw InputError("--ports: " + host + ":" + std::to_string(port) +
                     (err == EADDRINUSE ? " is in use (another imuposer live, or the official receiver?)"
                                        : std::string(" cannot be bound (") + std::strerror(err) + ")"));
  }
  return fd;
}

// Durations in 0.05 ms bins up to 2 s (beyond: the last bin): percentiles in constant memory, however long
// the run.
struct Histogram {
  static constexpr double kBinMs = 0.05;
  std::vector<long> bins = std::vector<long>(40000, 0);
  long count = 0;
  void add(double ms) {
    ++bins[std::clamp<long>(static_cast<long>(ms / kBinMs), 0, static_cast<long>(bins.size()) - 1)];
    ++count;
  }
  double percentile(double p) const {  // the bin's upper edge
    const long want = std::max<long>(1, static_cast<long>(std::ceil(p * count)));
    long seen = 0;
    for (std::size_t b = 0; b < bins.size(); ++b)
      if ((seen += bins[b]) >= want) return (b + 1) * kBinMs;
    return bins.size() * kBinMs;
  }
  std::string summary() const {
    std::ostringstream o;
    o.precision(3);
    o << percentile(0.5) << " ms median, " << percentile(0.99) << " ms 99th percentile";
    return o.str();
  }
};

// A datagram's arrival on the live clock (`now` = that clock when it was read): the kernel's receive stamp
// (SO_TIMESTAMPNS, the real-time clock) when present, else `now`.
double arrival_time(const msghdr& msg, double now) {
  for (const cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(const_cast<msghdr*>(&msg), const_cast<cmsghdr*>(c)))
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec stamp{}, real{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      ::clock_gettime(CLOCK_REALTIME, &real);
      const double waited = (real.tv_sec - stamp.tv_sec) + (real.tv_nsec - stamp.tv_nsec) * 1e-9;
      return now - std::clamp(waited, 0.0, 10.0);  // a clock step cannot move it far
    }
  return now;
}

std::string escaped(std::string_view d) {
  std::string out;
  for (const char c : d) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\') {
      out += "\\\\";
    } else if (u < 0x20 || u >= 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", u);
      out += b;
    } else {
      out += c;
    }
  }
  return out;
}

// The JSON line of one tick: {"tick", "t", "locations", "feeds": {"lw": "Left_watch", …}, "pose": 72 numbers,
// "root": [x, y, z] (metres, the model's world: +Y up, the stream starting at x = z = 0; zeros for a model without
// root motion)}.
std::string json_line(const LiveFrame& f) {
  nlohmann::ordered_json j;
  j["tick"] = f.tick;
  j["t"] = f.time;
  j["locations"] = f.locations.name();
  nlohmann::ordered_json feeds = nlohmann::ordered_json::object();
  for (int l = 0; l < kLocationCount; ++l)
    if (f.feeds[l]) feeds[kLocationNames[l]] = official_slot_name(f.feeds[l]->side, f.feeds[l]->device);
  j["feeds"] = feeds;
  std::vector<double> pose;
  for (const Eigen::Matrix3d& R : f.pose.rotations) {
    const Eigen::Vector3d a = matrix_to_axis_angle(R);
    pose.insert(pose.end(), {a.x(), a.y(), a.z()});
  }
  j["pose"] = pose;
  j["root"] = {f.pose.translation.x(), f.pose.translation.y(), f.pose.translation.z()};
  return j.dump() + "\n";
}

// The official receiver's output: "a…(15)#q…(20)$", the calibrated acceleration and orientation
// (w x y z) of its slots Left_phone, Left_watch, Left_headphone, Right_phone, Right_watch; a slot that
// feeds no location: zeros and (1 0 0 0).
std::string official_line(const LiveFrame& f) {
  const DeviceSlot slots[5] = {{DeviceKind::phone, Side::left},
                               {DeviceKind::watch, Side::left},
                               {DeviceKind::earbuds, Side::left},
                               {DeviceKind::phone, Side::right},
                               {DeviceKind::watch, Side::right}};
  std::ostringstream a, q;
  for (int s = 0; s < 5; ++s) {
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    Eigen::Quaterniond ori = Eigen::Quaterniond::Identity();
    for (int l = 0; l < kLocationCount; ++l)
      if (f.feeds[l] && (*f.feeds[l] == slots[s] ||
                         (slots[s].device == DeviceKind::earbuds && f.feeds[l]->device == DeviceKind::earbuds))) {
        acc = f.acceleration[l];
        ori = Eigen::Quaterniond(f.orientation[l]);
      }
    a << (s ? "," : "") << acc.x() << "," << acc.y() << "," << acc.z();
    q << (s ? "," : "") << ori.w() << "," << ori.x() << "," << ori.y() << "," << ori.z();
  }
  return a.str() + "#" + q.str() + "$";
}

// The view's skeleton: {"parents": [...], "rest_joints": [[x, y, z], ...]} (metres, the body's rest pose).
std::string body_json(const BodyModel& body) {
  const Vertices J = body.rest_joints();
  nlohmann::ordered_json j;
  j["parents"] = body.parents;
  nlohmann::ordered_json rest = nlohmann::ordered_json::array();
  for (int r = 0; r < J.rows(); ++r) rest.push_back({J(r, 0), J(r, 1), J(r, 2)});
  j["rest_joints"] = rest;
  return j.dump();
}

}  // namespace

CLI::App* add_live(CLI::App& app) {
  auto* cmd = add_command(app, "live");
  struct Args {
    std::string bind = "0.0.0.0", ports = "8001-8005", out_udp, official_out, view, model, body, record, allow;
    double duration = 0, calibrate_at = -1, delay_ms = 0;
    int threads = 1;
    bool no_refine = false, fp16 = false, replace = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--bind", a->bind, "Address to receive on (0.0.0.0: every interface, for phones on the Wi-Fi)")
      ->default_val("0.0.0.0");
  cmd->add_option("--ports", a->ports, "UDP ports, A-B or A,B,… (the apps' 8001–8005)")
      ->default_val("8001-8005")
      ->check(ports_check());
  cmd->add_option("--allow", a->allow,
                  "Take datagrams only from these sources, ADDR[/BITS],… (e.g. 192.168.1.0/24,127.0.0.1); others are "
                  "counted (not_allowed) and dropped. Default: any source that reaches the ports")
      ->check(allow_check());
  cmd->add_option("--out-udp", a->out_udp, "Send a JSON line per tick (pose, locations, feeds) to HOST:PORT");
  cmd->add_option("--official-out", a->official_out,
                  "Send the official receiver's text format (calibrated IMUs of its 5 slots) to HOST:PORT (its 7777)");
  cmd->add_option("--view", a->view,
                  "Serve the browser view at HOST:PORT (e.g. 127.0.0.1:8080: open http://127.0.0.1:8080/)");
  add_model_option(*cmd, a->model);
  add_body_option(*cmd, a->body);
  cmd->add_flag("--no-refine", a->no_refine, "Skip joint-rotation refinement");
  cmd->add_option("--threads", a->threads,
                  "The network's threads: 1 keeps ticks steady beside other work; 2 halves a tick's time on two idle "
                  "cores (H = 512)")
      ->default_val(1)
      ->check(CLI::Range(1, 2));
  cmd->add_flag("--fp16", a->fp16,
                "Keep the network's recurrent weights as 16-bit floats: ~0.6x a tick's time at H = 512 on AVX2/AVX-512 "
                "CPUs (joints move by ~0.01 degree); slower for the shipped H = 128");
  cmd->add_option("--calibrate-at", a->calibrate_at,
                  "Calibrate this many seconds after start (also: SIGUSR1, or a datagram \"calibrate\")")
      ->check(finite_range(0, 1e9));
  cmd->add_option("--delay-ms", a->delay_ms,
                  "How far behind the clock devices are read: 0 takes the newest samples (lowest latency); ~60 "
                  "interpolates across network jitter")
      ->default_val(0)
      ->check(finite_range(0, 1000));
  cmd->add_option("--duration", a->duration, "Stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->default_val(0)
      ->check(finite_range(0, 1e9));
  cmd->add_option("--record", a->record,
                  "Folder for packets.tsv, motions/live.npz and imu/live.npz (new or empty; see --replace)");
  cmd->add_flag("--replace", a->replace, "--record into a folder holding an earlier recording, replacing it");
  cmd->require_subcommand(0, 1);
  cmd->callback([a, cmd] {
    if (!cmd->get_subcommands().empty()) return;  // `live replay` ran instead
    if (a->replace && a->record.empty()) throw CLI::ValidationError("--replace", "goes with --record DIR");
    const PoseModel model = PoseModel::load_or_default(a->model);
    if (model.is_torchscript()) throw InputError("--model " + a->model + ": live needs a .npz model (not TorchScript)");
    std::optional<Endpoint> out, official;
    if (!a->out_udp.empty()) out = parse_endpoint(a->out_udp, "--out-udp");
    if (!a->official_out.empty()) official = parse_endpoint(a->official_out, "--official-out");
    const std::vector<int> ports = parse_ports(a->ports);
    const std::vector<AddressRange> allow =
        a->allow.empty() ? std::vector<AddressRange>{} : parse_address_ranges(a->allow);
    const BodyModel body = load_body_or_default(a->body);  // the view's mesh and the root tracker's feet
    std::unique_ptr<LiveView> view;
    if (!a->view.empty()) view = std::make_unique<LiveView>(a->view, "--view", body_json(body));
    std::vector<int> fds;
    for (const int p : ports) fds.push_back(bind_udp(a->bind, p));
    const auto sender = [](const Endpoint& e) {
      const int fd = ::socket(e.addr.ss_family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (fd < 0) throw InputError(std::string("cannot open a UDP socket to send (") + std::strerror(errno) + ")");
      return fd;
    };
    const int out_fd = out ? sender(*out) : -1, official_fd = official ? sender(*official) : -1;
    // packets.tsv: lines gathered per tick and written with one write() each, so a killed run leaves whole
    // lines (at most the last tick's missing) and a full disk shows at once.
    int packets_fd = -1;
    std::string packet_lines;
    bool packets_failed = false;
    if (!a->record.empty()) {
      ensure_directory(a->record);
      const fs::path tsv = fs::path(a->record) / "packets.tsv";
      if (!a->replace && !fs::is_empty(a->record))
        throw InputError("--record " + a->record +
                         ": holds files (an earlier recording?); give a new or empty folder, or --replace");
      // O_EXCL: of two runs given one folder at once, the second stops here instead of sharing the file.
      packets_fd = ::open(tsv.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (a->replace ? O_TRUNC : O_EXCL), 0644);
      if (packets_fd < 0)
        throw InputError(tsv.string() + (errno == EEXIST ? ": another run is recording into this folder"
                                                         : std::string(": cannot write (") + std::strerror(errno) + ")"));
      packet_lines = "# receiver_seconds\tport\tdatagram (\\xNN escapes)\n";
    }
    const auto flush_packets = [&] {
      if (packets_fd < 0 || packet_lines.empty() || packets_failed) return;
      std::string_view rest = packet_lines;
      while (!rest.empty()) {
        const ssize_t n = ::write(packets_fd, rest.data(), rest.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
          packets_failed = true;
          std::cerr << "live: " << a->record << "/packets.tsv: cannot write (" << std::strerror(errno)
                    << "): datagrams are no longer recorded\n";
          break;
        }
        rest.remove_prefix(static_cast<std::size_t>(n));
      }
      packet_lines.clear();
    };
    std::array<long, kPacketErrorKinds> bad_written{}, bad_unwritten{};
    std::array<double, kPacketErrorKinds> bad_written_at{};
    std::signal(SIGINT, on_stop);
    std::signal(SIGTERM, on_stop);
    std::signal(SIGUSR1, on_calibrate);
    LivePoseOptions lo;
    lo.refine = !a->no_refine;
    lo.delay_s = a->delay_ms / 1000;
    lo.threads = a->threads;
    lo.fp16_recurrent = a->fp16;
    lo.root_body = &body;  // a model with root motion: each pose carries the root (the JSON's "root")
    LivePoser live(model, lo);
    std::vector<LiveFrame> recorded;
    const auto t0 = std::chrono::steady_clock::now();
    const auto now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    constexpr double kTick = 1.0 / 25;
    double next_tick = kTick;
    long late = 0, send_failures = 0;
    Histogram tick_ms;  // each tick's compute time
    // Packet in → pose out (ms): per tick, from the arrival of the newest IMU datagram it used; and from
    // every IMU datagram's arrival to the first pose sent after it.
    Histogram newest_ms, every_ms;
    std::vector<double> arrivals;  // of the IMU datagrams since the last tick
    bool calibrated_at = false;
    std::array<bool, kPacketErrorKinds> reported{};
    long calibrations_ignored = 0;
    std::array<double, 3> last_calibration{-1e9, -1e9, -1e9};  // "calibrate", "… lying", "… worn"
    std::vector<pollfd> polls;
    for (const int fd : fds) polls.push_back({fd, POLLIN, 0});
    if (view) std::cerr << "live: the view is at http://" << a->view << "/\n";
    std::cerr << "live: model H = " << model.architecture().hidden << ", " << a->threads
              << (a->threads == 1 ? " thread, " : " threads, ") << (a->fp16 ? "fp16" : "float32")
              << " recurrent weights, refinement " << (a->no_refine ? "off" : "on") << "\n";
    std::cerr << "live: receiving on " << a->bind << " ports " << a->ports << "\n";
    // Reads every datagram waiting on any port (stamped with the time it is read).
    const auto drain = [&](int wait_ms) {
      if (::poll(polls.data(), polls.size(), wait_ms) < 0 && errno != EINTR)
        throw InputError(std::string("poll failed (") + std::strerror(errno) + ")");
      for (std::size_t i = 0; i < polls.size(); ++i) {
        if (!(polls[i].revents & POLLIN)) continue;
        char buf[kMaxPacketBytes + 512];
        alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
        for (;;) {  // everything waiting on this port
          iovec iov{buf, sizeof buf};
          sockaddr_storage from{};
          msghdr msg{};
          msg.msg_name = &from;
          msg.msg_namelen = sizeof from;
          msg.msg_iov = &iov;
          msg.msg_iovlen = 1;
          msg.msg_control = control;
          msg.msg_controllen = sizeof control;
          const ssize_t n = ::recvmsg(fds[i], &msg, 0);
          if (n < 0) break;
          const double t = arrival_time(msg, now());
          const std::string_view d(buf, static_cast<std::size_t>(n));
          const auto note = [&](PacketError e) {  // counted; logged once per kind
            if (e == PacketError::none || reported[static_cast<int>(e)]) return;
            reported[static_cast<int>(e)] = true;
            std::cerr << "live: a bad datagram (" << packet_error_name(e) << ") on port " << ports[i]
                      << "; further ones of this kind are counted, not logged\n";
          };
          const auto record = [&](PacketError e) {  // into packets.tsv; bad ones sampled
            if (packets_fd < 0) return;
            if (e != PacketError::none) {
              const int k = static_cast<int>(e);
              if (bad_written[k] >= kFullBad && t - bad_written_at[k] < 1) {
                ++bad_unwritten[k];
                return;
              }
              ++bad_written[k];
              bad_written_at[k] = t;
            }
            std::ostringstream line;
            line << t << '\t' << ports[i] << '\t' << escaped(d) << '\n';
            packet_lines += line.str();
          };
          if (!allow.empty() && !address_in(allow, from)) {
            live.count_dropped(PacketError::not_allowed);
            note(PacketError::not_allowed);
            record(PacketError::not_allowed);
            continue;
          }
          const std::string_view command = d.substr(0, d.find_last_not_of("\r\n") + 1);
          const int calibration = command == "calibrate" ? 0 : command == "calibrate lying" ? 1 : command == "calibrate worn" ? 2 : -1;
          if (calibration >= 0) {
            // A person calibrates once in seconds: repeats within 1 s are counted, not run (a flood of
            // them would cost the clock and the log).
            if (t - last_calibration[calibration] < 1) {
              ++calibrations_ignored;
              record(PacketError::too_frequent);
              continue;
            }
            last_calibration[calibration] = t;
            record(PacketError::none);
          }
          if (calibration == 0) {
            g_calibrate = true;
            continue;
          }
          if (calibration > 0) {
            double spread = 0;
            const bool lying = calibration == 1;
            const int n = lying ? live.calibrate_lying(t, &spread) : live.calibrate_worn(t, &spread);
            std::cerr << "live: "
                      << (lying ? "two-step calibration, step 1 (lying flat): "
                                : "two-step calibration, step 2 (worn): ")
                      << n << " device(s) (largest spread " << spread << "°"
                      << (spread > 5 ? ": a device moved — repeat this step still" : "")
                      << (!lying && n == 0 ? "; send \"calibrate lying\" first" : "") << ")\n";
            continue;
          }
          const long imu_before = live.counters().imu;
          const PacketError e = live.on_datagram(d, t);
          if (live.counters().imu > imu_before) arrivals.push_back(t);
          note(e);
          record(e);
        }
      }
    };
    for (;;) {
      drain(std::max(0, static_cast<int>((next_tick - now()) * 1000)));
      if (view) view->service(0);
      if (!calibrated_at && a->calibrate_at >= 0 && now() >= a->calibrate_at) {
        calibrated_at = true;
        g_calibrate = true;
      }
      if (g_calibrate.exchange(false)) {
        double spread = 0;
        const int n = live.calibrate(now(), &spread);
        std::cerr << "live: calibrated " << n << " device(s) (largest spread " << spread << "°"
                  << (spread > 5 ? ": a device moved — calibrate again standing still" : "") << ")\n";
      }
      // Every tick, none skipped; a late one is counted. At --duration the ticks still due are run too,
      // so a run always holds duration × 25 ticks however busy the machine was.
      const bool ending = g_stop || (a->duration > 0 && now() >= a->duration);
      while (now() >= next_tick && (a->duration == 0 || next_tick <= a->duration + 1e-9)) {
        if (now() - next_tick > kTick) ++late;
        drain(0);  // a late tick still sees what arrived meanwhile, stamped when it arrived
        const double tick_start = now();
        const LiveFrame f = live.tick(next_tick);
        tick_ms.add((now() - tick_start) * 1000);
        const std::string line = out_fd >= 0 || view ? json_line(f) : std::string();
        if (view) view->publish(line);
        if (out_fd >= 0) {
          if (::sendto(out_fd, line.data(), line.size(), 0, reinterpret_cast<const sockaddr*>(&out->addr), out->len) <
              0)
            ++send_failures;
        }
        if (official_fd >= 0) {
          const std::string line = official_line(f);
          if (::sendto(official_fd, line.data(), line.size(), 0, reinterpret_cast<const sockaddr*>(&official->addr),
                       official->len) < 0)
            ++send_failures;
        }
        if (!a->record.empty()) recorded.push_back(f);
        if (!arrivals.empty()) {
          const double sent = now();
          newest_ms.add((sent - *std::max_element(arrivals.begin(), arrivals.end())) * 1000);
          for (const double at : arrivals) every_ms.add((sent - at) * 1000);
          arrivals.clear();
        }
        next_tick += kTick;
        flush_packets();
      }
      if (ending) break;
    }
    for (const int fd : fds) ::close(fd);
    if (out_fd >= 0) ::close(out_fd);
    if (official_fd >= 0) ::close(official_fd);
    const LiveCounters& c = live.counters();
    std::ostringstream errors;
    for (int e = 1; e < kPacketErrorKinds; ++e)
      if (c.errors[e]) errors << " " << packet_error_name(static_cast<PacketError>(e)) << "=" << c.errors[e];
    std::cout << "live: " << c.ticks << " ticks (" << late << " late, " << c.ticks_without_devices
              << " without devices), " << c.datagrams << " datagrams (" << c.imu << " IMU, " << c.status
              << " status), bad:" << (errors.str().empty() ? " none" : errors.str())
              << (send_failures ? ", " + std::to_string(send_failures) + " sends failed" : std::string())
              << (calibrations_ignored
                      ? ", " + std::to_string(calibrations_ignored) + " calibration commands ignored (within 1 s)"
                      : std::string())
              << "\n";
    if (view)
      std::cout << "live: the view answered " << view->requests() << " request(s); " << view->events_dropped()
                << " pose(s) not sent to viewers reading too slowly\n";
    if (tick_ms.count) std::cout << "live: a tick took " << tick_ms.summary() << "\n";
    if (newest_ms.count)
      std::cout << "live: packet in → pose out: " << newest_ms.summary() << " (each pose from its newest datagram); "
                << every_ms.summary() << " (every datagram, waiting for its tick)\n";
    struct rusage usage {};
    if (::getrusage(RUSAGE_SELF, &usage) == 0) std::cout << "live: peak memory " << usage.ru_maxrss / 1024 << " MiB\n";
    if (!a->record.empty() && !recorded.empty()) {
      Motion m;
      m.fps = 25;
      ImuSequence imu;
      imu.fps = 25;
      for (const LiveFrame& f : recorded) {
        m.frames.push_back(f.pose);
        std::array<Eigen::Vector3d, kLocationCount> acc;
        std::array<Eigen::Matrix3d, kLocationCount> ori;
        for (int l = 0; l < kLocationCount; ++l) {
          const bool here = f.locations.has(static_cast<Location>(l));
          acc[l] = here ? f.acceleration[l] : Eigen::Vector3d::Zero();
          ori[l] = here ? f.orientation[l] : Eigen::Matrix3d::Identity();  // absent: identity, zero acceleration
        }
        imu.acceleration.push_back(acc);
        imu.orientation.push_back(ori);
      }
      for (const char* sub : {"motions", "imu"}) ensure_directory((fs::path(a->record) / sub).string());
      write_amass_motion(m, (fs::path(a->record) / "motions" / "live.npz").string());
      write_imu_file(imu, (fs::path(a->record) / "imu" / "live.npz").string());
      nlohmann::ordered_json ticks = nlohmann::ordered_json::array();
      for (const LiveFrame& f : recorded)
        ticks.push_back({{"tick", f.tick}, {"t", f.time}, {"locations", f.locations.name()}});
      write_text_file((fs::path(a->record) / "ticks.json").string(), ticks.dump() + "\n");
      std::cout << "live: recorded " << recorded.size() << " ticks in " << a->record << "\n";
    }
    if (packets_fd >= 0) {
      long unwritten = 0;
      std::ostringstream kinds;
      for (int e = 1; e < kPacketErrorKinds; ++e)
        if (bad_unwritten[e]) {
          unwritten += bad_unwritten[e];
          kinds << " " << packet_error_name(static_cast<PacketError>(e)) << "=" << bad_unwritten[e];
        }
      if (unwritten)
        packet_lines += "# " + std::to_string(unwritten) + " bad datagrams not written (of each kind the first " +
                        std::to_string(kFullBad) + ", then one a second):" + kinds.str() + "\n";
      flush_packets();
      const bool closed = ::close(packets_fd) == 0;
      if (packets_failed || !closed)
        throw InputError(a->record + "/packets.tsv: cannot write (the disk is full?): it is cut short");
    }
  });
  return cmd;
}

}  // namespace imuposer::cli
