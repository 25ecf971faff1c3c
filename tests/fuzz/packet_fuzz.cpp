// libFuzzer target: arbitrary bytes as one UDP datagram of the live mode (live/packet.h). Parsing must
// return a packet or one error kind — never crash, hang or trip a sanitizer — and a parsed IMU packet's
// orientation is a unit quaternion (the earbuds' axis fix keeps it one).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "imuposer/live/packet.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const imuposer::ParseResult r = imuposer::parse_packet(std::string_view(reinterpret_cast<const char*>(data), size));
  if (r.packet.has_value() == (r.error != imuposer::PacketError::none)) std::abort();
  if (r.packet && r.packet->kind == imuposer::Packet::Kind::imu) {
    imuposer::ImuPacket p = r.packet->imu;
    if (std::abs(p.orientation.norm() - 1.0) > 1e-9) std::abort();
    imuposer::earbuds_to_phone_axes(p);
    if (!(std::abs(p.orientation.norm() - 1.0) < 1e-9) || !p.acceleration.allFinite()) std::abort();
  }
  return 0;
}
