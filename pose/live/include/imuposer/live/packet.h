// The messages the IMUPoser phone/watch/earbuds apps send over UDP (one datagram each, UTF-8 text),
// and the status message this project defines for active device tracking.
//
// IMU message (the official apps'):  "SIDE;DEVICE:" then whitespace-separated numbers
//     unix_time sensor_time ax ay az qx qy qz qw [roll pitch yaw]
//   SIDE    left | right (the official receiver's device slots: Left_phone, Left_watch, Left_headphone,
//           Right_phone, Right_watch)
//   DEVICE  phone | watch | headphone (the apps' name for earbuds; "earbuds" is accepted too)
//   unix_time  seconds since 1970 on the device's clock when it sent; sensor_time seconds on the
//              sensor's monotonic clock when it sampled (the resampling uses these)
//   a       acceleration in m/s², in the device's frame (gravity removed by the OS)
//   q       orientation device → the device's world frame, a unit quaternion x y z w
//   roll pitch yaw  radians (the 12-number form; ignored: q says the same)
//   The text "stop" ends a device's stream.
//
// Status message (this project's, for device tracking):  "SIDE;DEVICE;status:" then key=value pairs
//     t=UNIX_TIME screen=on|off proximity=near|far call=on|off connected=on|off moving=on|off uwb=METRES
//   any subset, any order; a key not given keeps its last value. uwb: the watch–phone distance the
//   phone's UWB ranging measured (either device may send it).
//
// Parsing never throws: a datagram is either a packet or one PacketError (counted by kind).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace imuposer {

enum class DeviceKind : std::uint8_t { phone = 0, watch = 1, earbuds = 2 };
enum class Side : std::uint8_t { left = 0, right = 1 };
inline constexpr int kDeviceKinds = 3;
extern const std::array<const char*, kDeviceKinds> kDeviceKindNames;  // "phone" "watch" "earbuds"

enum class PacketError : std::uint8_t {
  none = 0,
  empty,           // no bytes, or only whitespace
  too_long,        // more than kMaxPacketBytes
  not_text,        // NUL or other control bytes, or invalid UTF-8
  no_header,       // no "SIDE;DEVICE:" before the numbers
  unknown_side,    // SIDE is not left or right
  unknown_device,  // DEVICE is not phone, watch, headphone or earbuds
  bad_number,      // a field that is not a number
  wrong_count,     // neither 9 nor 12 numbers
  not_finite,      // NaN or infinity
  bad_quaternion,  // |q| far from 1 (outside [0.9, 1.1]) or zero
  bad_status,      // a status pair that is not key=value with a known key and value
  out_of_range,    // a number no phone sends (see the bounds below): finite, but not a reading
  // Counted by the receiver, never returned by parse_packet:
  too_frequent,  // more of one device's samples in one tick than LivePoseOptions::max_samples_per_tick
  not_allowed,   // from a source outside `live --allow`
};
inline constexpr int kPacketErrorKinds = 15;

// What a phone, watch or earbuds can send (beyond: out_of_range). Consumer IMUs saturate at 16–32 g
// (157–314 m/s²); 1000 m/s² (~100 g) leaves room for any of them and keeps every value finite in the
// model's float32 input. Times are seconds ≥ 0 and before 2286 (1e10 s); roll/pitch/yaw are ignored
// but bounded (radians, or degrees from an app that sends those); UWB ranges reach ~100 m.
inline constexpr double kMaxAcceleration = 1000;  // m/s², each component
inline constexpr double kMaxTime = 1e10;          // s, unix and sensor time, status t
inline constexpr double kMaxAngle = 1000;         // the 12-number form's roll, pitch, yaw
inline constexpr double kMaxUwbMetres = 1000;
// "empty", "too_long", …: for logs and the server's counters.
const char* packet_error_name(PacketError e);

inline constexpr std::size_t kMaxPacketBytes = 1024;  // the official receiver's recvfrom size

struct ImuPacket {
  Side side = Side::left;
  DeviceKind device = DeviceKind::phone;
  double unix_time = 0, sensor_time = 0;                            // seconds
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();           // m/s², device frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // device → device world, normalized
};

// What a status message set (nullopt: not in this message).
struct StatusPacket {
  Side side = Side::left;
  DeviceKind device = DeviceKind::phone;
  std::optional<double> unix_time;
  std::optional<bool> screen_on, proximity_near, in_call, connected, moving;
  std::optional<double> uwb_m;  // metres, ≥ 0
};

struct Packet {
  enum class Kind { imu, status, stop } kind = Kind::imu;
  ImuPacket imu;        // kind imu
  StatusPacket status;  // kind status
};

struct ParseResult {
  std::optional<Packet> packet;
  PacketError error = PacketError::none;  // when !packet
};

ParseResult parse_packet(std::string_view datagram);

// The official receiver's earbuds correction: the headphone app reports its axes differently from the
// phone's. Euler angles (xyz) (x, y, z) → (−x, z, y), acceleration (x, y, z) → (−x, z, y).
void earbuds_to_phone_axes(ImuPacket& p);
// Its inverse (what the headphone app would send for a reading in the phone's axes), for replays:
// earbuds_to_phone_axes(phone_to_earbuds_axes(p)) is p.
void phone_to_earbuds_axes(ImuPacket& p);

// The datagrams the apps send (what parse_packet reads back): "left;phone:" + unix time, sensor time,
// acceleration xyz, quaternion xyzw (the 9-number form; earbuds: the caller turns the axes first, with
// phone_to_earbuds_axes), and "left;phone;status:" + the status's set fields. For replays and the study.
std::string imu_datagram(const ImuPacket& p);
std::string status_datagram(const StatusPacket& s);

// The device slot name the official receiver uses ("Left_phone", "Right_watch", "Left_headphone").
std::string official_slot_name(Side side, DeviceKind device);

}  // namespace imuposer
