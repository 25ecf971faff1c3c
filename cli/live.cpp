// `imuposer live [--bind ADDR] [--ports 8001-8005] [--out-udp HOST:PORT] [--official-out HOST:PORT]
//                [--model FILE] [--no-refine] [--calibrate-at S] [--duration S] [--record DIR]`
// The live system: the IMUPoser apps' UDP datagrams in (any device on any of the ports; the message
// names it), a pose out every 40 ms (live_pose/live_poser.h): a JSON line per tick to --out-udp, and the
// official receiver's text format (calibrated acc/quaternions of its five device slots) to
// --official-out. Calibration (reference: stand still in the rest pose, facing forward): at
// --calibrate-at seconds, on SIGUSR1, or on a datagram "calibrate". Stops after --duration, or on
// SIGINT/SIGTERM; then prints what it counted and writes --record (packets.tsv as it goes;
// motions/live.npz and imu/live.npz at the end, for `report --motions DIR/motions --imu DIR/imu`).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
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

// "8001-8005" or "8001,8003" → ports; InputError otherwise.
std::vector<int> parse_ports(const std::string& text) {
  std::vector<int> out;
  std::stringstream list(text);
  for (std::string part; std::getline(list, part, ',');) {
    const std::size_t dash = part.find('-');
    try {
      std::size_t used = 0;
      const int a = std::stoi(part.substr(0, dash), &used);
      const int b = dash == std::string::npos ? a : std::stoi(part.substr(dash + 1));
      if (a < 1 || b > 65535 || b < a || b - a > 64) throw std::invalid_argument(part);
      for (int p = a; p <= b; ++p) out.push_back(p);
    } catch (const std::exception&) {
      throw InputError("--ports " + text + ": expected ports 1–65535 as A-B or A,B,…");
    }
  }
  if (out.empty()) throw InputError("--ports " + text + ": no ports");
  return out;
}

int bind_udp(const std::string& host, int port) {
  const Endpoint e = parse_endpoint(host + ":" + std::to_string(port), "--bind");
  const int fd = ::socket(e.addr.ss_family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw InputError("--bind " + host + ": cannot open a UDP socket (" + std::strerror(errno) + ")");
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&e.addr), e.len) != 0) {
    const int err = errno;
    ::close(fd);
    throw InputError("--ports: " + host + ":" + std::to_string(port) +
                     (err == EADDRINUSE ? " is in use (another imuposer live, or the official receiver?)"
                                        : std::string(" cannot be bound (") + std::strerror(err) + ")"));
  }
  return fd;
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

// The JSON line of one tick: {"tick", "t", "locations", "feeds": {"lw": "Left_watch", …}, "pose": 72 numbers}.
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
    std::string bind = "0.0.0.0", ports = "8001-8005", out_udp, official_out, view, model, body, record;
    double duration = 0, calibrate_at = -1, delay_ms = 0;
    bool no_refine = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--bind", a->bind, "Address to receive on (0.0.0.0: every interface, for phones on the Wi-Fi)")
      ->default_val("0.0.0.0");
  cmd->add_option("--ports", a->ports, "UDP ports, A-B or A,B,… (the apps' 8001–8005)")->default_val("8001-8005");
  cmd->add_option("--out-udp", a->out_udp, "Send a JSON line per tick (pose, locations, feeds) to HOST:PORT");
  cmd->add_option("--official-out", a->official_out,
                  "Send the official receiver's text format (calibrated IMUs of its 5 slots) to HOST:PORT (its 7777)");
  cmd->add_option("--view", a->view,
                  "Serve the browser view at HOST:PORT (e.g. 127.0.0.1:8080: open http://127.0.0.1:8080/)");
  add_model_option(*cmd, a->model);
  add_body_option(*cmd, a->body);
  cmd->add_flag("--no-refine", a->no_refine, "Skip joint-rotation refinement");
  cmd->add_option("--calibrate-at", a->calibrate_at,
                  "Calibrate this many seconds after start (also: SIGUSR1, or a datagram \"calibrate\")");
  cmd->add_option("--delay-ms", a->delay_ms,
                  "How far behind the clock devices are read: 0 takes the newest samples (lowest latency); ~60 "
                  "interpolates across network jitter")
      ->default_val(0);
  cmd->add_option("--duration", a->duration, "Stop after this many seconds (0: at SIGINT/SIGTERM)")->default_val(0);
  cmd->add_option("--record", a->record, "Folder for packets.tsv, motions/live.npz and imu/live.npz");
  cmd->require_subcommand(0, 1);
  cmd->callback([a, cmd] {
    if (!cmd->get_subcommands().empty()) return;  // `live replay` ran instead
    if (!(a->duration >= 0)) throw InputError("--duration must be ≥ 0");
    if (!(a->delay_ms >= 0 && a->delay_ms <= 1000)) throw InputError("--delay-ms must be in 0–1000");
    const PoseModel model = PoseModel::load_or_default(a->model);
    if (model.is_torchscript()) throw InputError("--model " + a->model + ": live needs a .npz model (not TorchScript)");
    std::optional<Endpoint> out, official;
    if (!a->out_udp.empty()) out = parse_endpoint(a->out_udp, "--out-udp");
    if (!a->official_out.empty()) official = parse_endpoint(a->official_out, "--official-out");
    const std::vector<int> ports = parse_ports(a->ports);
    std::unique_ptr<LiveView> view;
    if (!a->view.empty())
      view = std::make_unique<LiveView>(a->view, "--view", body_json(load_body_or_default(a->body)));
    std::vector<int> fds;
    for (const int p : ports) fds.push_back(bind_udp(a->bind, p));
    const auto sender = [](const Endpoint& e) {
      const int fd = ::socket(e.addr.ss_family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (fd < 0) throw InputError(std::string("cannot open a UDP socket to send (") + std::strerror(errno) + ")");
      return fd;
    };
    const int out_fd = out ? sender(*out) : -1, official_fd = official ? sender(*official) : -1;
    std::ofstream packets;
    if (!a->record.empty()) {
      ensure_directory(a->record);
      packets.open(fs::path(a->record) / "packets.tsv", std::ios::trunc);
      if (!packets) throw InputError(a->record + "/packets.tsv: cannot write");
      packets << "# receiver_seconds\tport\tdatagram (\\xNN escapes)\n";
    }
    std::signal(SIGINT, on_stop);
    std::signal(SIGTERM, on_stop);
    std::signal(SIGUSR1, on_calibrate);
    LivePoseOptions lo;
    lo.refine = !a->no_refine;
    lo.delay_s = a->delay_ms / 1000;
    LivePoser live(model, lo);
    std::vector<LiveFrame> recorded;
    const auto t0 = std::chrono::steady_clock::now();
    const auto now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    constexpr double kTick = 1.0 / 25;
    double next_tick = kTick;
    long late = 0, send_failures = 0;
    std::vector<double> tick_ms;  // each tick's compute time
    bool calibrated_at = false;
    std::array<bool, kPacketErrorKinds> reported{};
    std::vector<pollfd> polls;
    for (const int fd : fds) polls.push_back({fd, POLLIN, 0});
    if (view) std::cerr << "live: the view is at http://" << a->view << "/\n";
    std::cerr << "live: receiving on " << a->bind << " ports " << a->ports << "\n";
    // Reads every datagram waiting on any port (stamped with the time it is read).
    const auto drain = [&](int wait_ms) {
      if (::poll(polls.data(), polls.size(), wait_ms) < 0 && errno != EINTR)
        throw InputError(std::string("poll failed (") + std::strerror(errno) + ")");
      for (std::size_t i = 0; i < polls.size(); ++i) {
        if (!(polls[i].revents & POLLIN)) continue;
        char buf[kMaxPacketBytes + 512];
        for (;;) {  // everything waiting on this port
          const ssize_t n = ::recv(fds[i], buf, sizeof buf, 0);
          if (n < 0) break;
          const double t = now();
          const std::string_view d(buf, static_cast<std::size_t>(n));
          if (packets) packets << t << '\t' << ports[i] << '\t' << escaped(d) << '\n';
          if (d == "calibrate" || d == "calibrate\n") {
            g_calibrate = true;
            continue;
          }
          const PacketError e = live.on_datagram(d, t);
          if (e != PacketError::none && !reported[static_cast<int>(e)]) {  // once per kind
            reported[static_cast<int>(e)] = true;
            std::cerr << "live: a bad datagram (" << packet_error_name(e) << ") on port " << ports[i]
                      << "; further ones of this kind are counted, not logged\n";
          }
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
        tick_ms.push_back((now() - tick_start) * 1000);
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
        next_tick += kTick;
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
              << (send_failures ? ", " + std::to_string(send_failures) + " sends failed" : std::string()) << "\n";
    if (!tick_ms.empty()) {
      std::sort(tick_ms.begin(), tick_ms.end());
      std::cout << "live: a tick took " << tick_ms[tick_ms.size() / 2] << " ms (median), "
                << tick_ms[tick_ms.size() * 99 / 100] << " ms (99th percentile)\n";
    }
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
  });
  return cmd;
}

}  // namespace imuposer::cli
