#include "imuposer/live/packet.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

namespace imuposer {

const std::array<const char*, kDeviceKinds> kDeviceKindNames = {"phone", "watch", "earbuds"};

const char* packet_error_name(PacketError e) {
  static const char* names[kPacketErrorKinds] = {"none",        "empty",        "too_long",       "not_text",
                                                 "no_header",   "unknown_side", "unknown_device", "bad_number",
                                                 "wrong_count", "not_finite",   "bad_quaternion", "bad_status",
                                                 "out_of_range", "too_frequent", "not_allowed"};
  const auto i = static_cast<std::size_t>(e);
  return i < kPacketErrorKinds ? names[i] : "unknown";
}

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// UTF-8 byte structure (lead and continuation bytes) without control bytes other than whitespace.
bool is_text(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if ((c < 0x20 && !is_space(static_cast<char>(c))) || c == 0x7f) return false;
      ++i;
      continue;
    }
    std::size_t n = 0;  // continuation bytes
    if (c >= 0xc2 && c <= 0xdf)
      n = 1;
    else if (c >= 0xe0 && c <= 0xef)
      n = 2;
    else if (c >= 0xf0 && c <= 0xf4)
      n = 3;
    else
      return false;
    if (s.size() - i <= n) return false;
    for (std::size_t k = 1; k <= n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return false;
    i += n + 1;
  }
  return true;
}

bool parse_side(std::string_view s, Side& out) {
  const std::string l = lower(trim(s));
  if (l == "left")
    out = Side::left;
  else if (l == "right")
    out = Side::right;
  else
    return false;
  return true;
}

bool parse_device(std::string_view s, DeviceKind& out) {
  const std::string l = lower(trim(s));
  if (l == "phone")
    out = DeviceKind::phone;
  else if (l == "watch")
    out = DeviceKind::watch;
  else if (l == "headphone" || l == "headphones" || l == "earbuds")
    out = DeviceKind::earbuds;
  else
    return false;
  return true;
}

// A decimal number ("1.5", "-2e-3", "nan", "inf"): false when `s` is not one whole number.
bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

std::vector<std::string_view> split_spaces(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

bool parse_on_off(std::string_view v, const char* on, const char* off, std::optional<bool>& out) {
  const std::string l = lower(v);
  if (l == on || l == "1" || l == "true")
    out = true;
  else if (l == off || l == "0" || l == "false")
    out = false;
  else
    return false;
  return true;
}

ParseResult fail(PacketError e) {
  ParseResult r;
  r.error = e;
  return r;
}

ParseResult parse_status(Side side, DeviceKind device, std::string_view body) {
  Packet p;
  p.kind = Packet::Kind::status;
  p.status.side = side;
  p.status.device = device;
  for (const std::string_view pair : split_spaces(body)) {
    const std::size_t eq = pair.find('=');
    if (eq == std::string_view::npos || eq == 0) return fail(PacketError::bad_status);
    const std::string key = lower(pair.substr(0, eq));
    const std::string_view value = pair.substr(eq + 1);
    StatusPacket& s = p.status;
    bool ok = false;
    if (key == "t" || key == "uwb") {
      double x = 0;
      if (!parse_double(value, x)) return fail(PacketError::bad_status);
      if (!std::isfinite(x)) return fail(PacketError::not_finite);
      if (!(x >= 0 && x <= (key == "t" ? kMaxTime : kMaxUwbMetres))) return fail(PacketError::out_of_range);
      if (key == "t")
        s.unix_time = x;
      else
        s.uwb_m = x;
      ok = true;
    } else if (key == "screen") {
      ok = parse_on_off(value, "on", "off", s.screen_on);
    } else if (key == "proximity") {
      ok = parse_on_off(value, "near", "far", s.proximity_near);
    } else if (key == "call") {
      ok = parse_on_off(value, "on", "off", s.in_call);
    } else if (key == "connected") {
      ok = parse_on_off(value, "on", "off", s.connected);
    } else if (key == "moving") {
      ok = parse_on_off(value, "on", "off", s.moving);
    }
    if (!ok) return fail(PacketError::bad_status);
  }
  ParseResult r;
  r.packet = std::move(p);
  return r;
}

}  // namespace

ParseResult parse_packet(std::string_view datagram) {
  if (datagram.size() > kMaxPacketBytes) return fail(PacketError::too_long);
  if (!is_text(datagram)) return fail(PacketError::not_text);
  const std::string_view msg = trim(datagram);
  if (msg.empty()) return fail(PacketError::empty);
  if (lower(msg) == "stop") {
    ParseResult r;
    r.packet = Packet{Packet::Kind::stop, {}, {}};
    return r;
  }
  const std::size_t semi = msg.find(';'), colon = msg.find(':');
  if (semi == std::string_view::npos || colon == std::string_view::npos || colon < semi)
    return fail(PacketError::no_header);
  Side side;
  if (!parse_side(msg.substr(0, semi), side)) return fail(PacketError::unknown_side);
  std::string_view device_text = msg.substr(semi + 1, colon - semi - 1);
  bool status = false;
  if (const std::size_t semi2 = device_text.find(';'); semi2 != std::string_view::npos) {
    if (lower(trim(device_text.substr(semi2 + 1))) != "status") return fail(PacketError::no_header);
    status = true;
    device_text = device_text.substr(0, semi2);
  }
  DeviceKind device;
  if (!parse_device(device_text, device)) return fail(PacketError::unknown_device);
  const std::string_view body = msg.substr(colon + 1);
  if (status) return parse_status(side, device, body);
  const std::vector<std::string_view> fields = split_spaces(body);
  if (fields.size() != 9 && fields.size() != 12) {
    // A number that is not one is the better-named error when the count is also off.
    for (const std::string_view f : fields) {
      double x;
      if (!parse_double(f, x)) return fail(PacketError::bad_number);
    }
    return fail(PacketError::wrong_count);
  }
  double v[12];
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!parse_double(fields[i], v[i])) return fail(PacketError::bad_number);
    if (!std::isfinite(v[i])) return fail(PacketError::not_finite);
  }
  const auto within = [&](std::size_t from, std::size_t to, double lo, double hi) {
    for (std::size_t i = from; i < to && i < fields.size(); ++i)
      if (!(v[i] >= lo && v[i] <= hi)) return false;
    return true;
  };
  if (!within(0, 2, 0, kMaxTime) || !within(2, 5, -kMaxAcceleration, kMaxAcceleration) ||
      !within(9, 12, -kMaxAngle, kMaxAngle))
    return fail(PacketError::out_of_range);
  Packet p;
  p.kind = Packet::Kind::imu;
  ImuPacket& m = p.imu;
  m.side = side;
  m.device = device;
  m.unix_time = v[0];
  m.sensor_time = v[1];
  m.acceleration = Eigen::Vector3d(v[2], v[3], v[4]);
  Eigen::Quaterniond q(v[8], v[5], v[6], v[7]);  // Eigen: (w, x, y, z)
  const double norm = q.norm();
  if (!(norm >= 0.9 && norm <= 1.1)) return fail(PacketError::bad_quaternion);
  q.normalize();
  m.orientation = q;
  ParseResult r;
  r.packet = std::move(p);
  return r;
}

namespace {

// scipy's "xyz" Euler angles are extrinsic, R = Rz(c) · Ry(b) · Rx(a), decomposed with b in [−π/2, π/2]
// (what the official receiver's as_euler returns; another decomposition maps to another rotation).
Eigen::Vector3d scipy_xyz(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0))};
}
Eigen::Quaterniond from_scipy_xyz(const Eigen::Vector3d& abc) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(abc.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(abc.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(abc.x(), Eigen::Vector3d::UnitX()))
      .normalized();
}
// The axis swap of both directions: (x, y, z) → (−x, z, y) (its own inverse).
Eigen::Vector3d swap_axes(const Eigen::Vector3d& v) {
  return {-v.x(), v.z(), v.y()};
}

}  // namespace

void earbuds_to_phone_axes(ImuPacket& p) {
  p.orientation = from_scipy_xyz(swap_axes(scipy_xyz(p.orientation.toRotationMatrix())));
  p.acceleration = swap_axes(p.acceleration);
}

void phone_to_earbuds_axes(ImuPacket& p) {
  // Wanted: the rotation whose scipy angles, swapped, give this one. Of this rotation's two
  // decompositions (a, b, c) take the one with c in [−π/2, π/2]: swapped back, c is then the middle angle,
  // so the result's own scipy decomposition is the swapped triple.
  Eigen::Vector3d abc = scipy_xyz(p.orientation.toRotationMatrix());
  if (std::abs(abc.z()) > M_PI / 2)  // the other decomposition: (a + π, π − b, c ± π)
    abc = {abc.x() + M_PI, M_PI - abc.y(), abc.z() + (abc.z() > 0 ? -M_PI : M_PI)};
  p.orientation = from_scipy_xyz(swap_axes(abc));
  p.acceleration = swap_axes(p.acceleration);
}

std::string official_slot_name(Side side, DeviceKind device) {
  static const char* devices[kDeviceKinds] = {"phone", "watch", "headphone"};
  return std::string(side == Side::left ? "Left_" : "Right_") + devices[static_cast<int>(device)];
}

namespace {
std::string header(Side side, DeviceKind device) {
  return std::string(side == Side::left ? "left;" : "right;") + (device == DeviceKind::phone   ? "phone"
                                                                 : device == DeviceKind::watch ? "watch"
                                                                                               : "headphone");
}
}  // namespace

std::string imu_datagram(const ImuPacket& p) {
  char buf[400];
  std::snprintf(buf, sizeof buf, ":%.6f %.6f %.9g %.9g %.9g %.9g %.9g %.9g %.9g", p.unix_time, p.sensor_time,
                p.acceleration.x(), p.acceleration.y(), p.acceleration.z(), p.orientation.x(), p.orientation.y(),
                p.orientation.z(), p.orientation.w());
  return header(p.side, p.device) + buf;
}

std::string status_datagram(const StatusPacket& s) {
  std::string out = header(s.side, s.device) + ";status:";
  const auto flag = [&](const char* key, const std::optional<bool>& v, const char* on, const char* off) {
    if (v) out += std::string(" ") + key + "=" + (*v ? on : off);
  };
  char buf[64];
  if (s.unix_time) {
    std::snprintf(buf, sizeof buf, " t=%.6f", *s.unix_time);
    out += buf;
  }
  flag("screen", s.screen_on, "on", "off");
  flag("proximity", s.proximity_near, "near", "far");
  flag("call", s.in_call, "on", "off");
  flag("connected", s.connected, "on", "off");
  flag("moving", s.moving, "on", "off");
  if (s.uwb_m) {
    std::snprintf(buf, sizeof buf, " uwb=%.4f", *s.uwb_m);
    out += buf;
  }
  return out;
}

}  // namespace imuposer
