#include "imuposer/live/packet.h"

#include <gtest/gtest.h>

#include <string>

namespace imuposer {
namespace {

TEST(Packet, TheOfficialAppsMessagesParse) {
  const ParseResult r = parse_packet(
      "left;phone:1700000000.25 812.5 0.1 -0.2 9.5 0.25130195 -0.13286839 0.53227058 0.79742169 0.3 -0.5 1.1\n");
  ASSERT_TRUE(r.packet) << packet_error_name(r.error);
  ASSERT_EQ(r.packet->kind, Packet::Kind::imu);
  const ImuPacket& p = r.packet->imu;
  EXPECT_EQ(p.side, Side::left);
  EXPECT_EQ(p.device, DeviceKind::phone);
  EXPECT_DOUBLE_EQ(p.unix_time, 1700000000.25);
  EXPECT_DOUBLE_EQ(p.sensor_time, 812.5);
  EXPECT_TRUE(p.acceleration.isApprox(Eigen::Vector3d(0.1, -0.2, 9.5)));
  EXPECT_NEAR(p.orientation.x(), 0.25130195, 1e-7);
  EXPECT_NEAR(p.orientation.w(), 0.79742169, 1e-7);
  // The 9-number form; the headphone app's name for earbuds; sides in any case; extra spaces.
  const ParseResult nine = parse_packet("Right;headphone:  1 2  0 0 0  0 0 0 1");
  ASSERT_TRUE(nine.packet) << packet_error_name(nine.error);
  EXPECT_EQ(nine.packet->imu.device, DeviceKind::earbuds);
  EXPECT_EQ(nine.packet->imu.side, Side::right);
  EXPECT_EQ(parse_packet("right;watch:1 2 0 0 0 0 0 0 1").packet->imu.device, DeviceKind::watch);
  EXPECT_EQ(parse_packet("stop").packet->kind, Packet::Kind::stop);
  EXPECT_EQ(official_slot_name(Side::left, DeviceKind::earbuds), "Left_headphone");
  // A slightly unnormalized quaternion is normalized (float32 on the device).
  const ParseResult q = parse_packet("left;phone:1 2 0 0 0 0 0 0 1.02");
  ASSERT_TRUE(q.packet);
  EXPECT_NEAR(q.packet->imu.orientation.norm(), 1.0, 1e-12);
}

TEST(Packet, StatusMessagesSetOnlyWhatTheyName) {
  const ParseResult r = parse_packet("left;phone;status: t=12.5 screen=off proximity=near uwb=0.42");
  ASSERT_TRUE(r.packet) << packet_error_name(r.error);
  ASSERT_EQ(r.packet->kind, Packet::Kind::status);
  const StatusPacket& s = r.packet->status;
  EXPECT_EQ(*s.unix_time, 12.5);
  EXPECT_EQ(*s.screen_on, false);
  EXPECT_EQ(*s.proximity_near, true);
  EXPECT_DOUBLE_EQ(*s.uwb_m, 0.42);
  EXPECT_FALSE(s.in_call);
  EXPECT_FALSE(s.connected);
  const StatusPacket w = parse_packet("right;watch;status:connected=on moving=1").packet->status;
  EXPECT_EQ(w.device, DeviceKind::watch);
  EXPECT_EQ(*w.connected, true);
  EXPECT_EQ(*w.moving, true);
  EXPECT_EQ(parse_packet("left;phone;status:").packet->kind, Packet::Kind::status);  // a keep-alive
}

TEST(Packet, EveryMalformedDatagramIsOneErrorKind) {
  const auto err = [](std::string_view d) { return parse_packet(d).error; };
  EXPECT_EQ(err(""), PacketError::empty);
  EXPECT_EQ(err(" \n"), PacketError::empty);
  EXPECT_EQ(err(std::string(1025, 'a')), PacketError::too_long);
  EXPECT_EQ(err(std::string("left;phone:1 2\0 0 0 0 0 0 0 1", 29)), PacketError::not_text);
  EXPECT_EQ(err("left;phone:\xff 2 0 0 0 0 0 0 1"), PacketError::not_text);
  EXPECT_EQ(err("left;phone:\xc3"), PacketError::not_text);  // a UTF-8 lead byte cut off
  EXPECT_EQ(err("1 2 0 0 0 0 0 0 1"), PacketError::no_header);
  EXPECT_EQ(err("left:phone;1 2 0 0 0 0 0 0 1"), PacketError::no_header);
  EXPECT_EQ(err("up;phone:1 2 0 0 0 0 0 0 1"), PacketError::unknown_side);
  EXPECT_EQ(err("left;ring:1 2 0 0 0 0 0 0 1"), PacketError::unknown_device);
  EXPECT_EQ(err("left;phone:1 2 0 0 x 0 0 0 1"), PacketError::bad_number);
  EXPECT_EQ(err("left;phone:1 2 0 0 0 0 0 0"), PacketError::wrong_count);
  EXPECT_EQ(err("left;phone:1 2 0 0 0 0 0 0 1 0"), PacketError::wrong_count);
  EXPECT_EQ(err("left;phone:1 2 0 nan 0 0 0 0 1"), PacketError::not_finite);
  EXPECT_EQ(err("left;phone:1 2 0 inf 0 0 0 0 1"), PacketError::not_finite);
  EXPECT_EQ(err("left;phone:1 2 0 0 0 0 0 0 0"), PacketError::bad_quaternion);
  EXPECT_EQ(err("left;phone:1 2 0 0 0 0 0 0 5"), PacketError::bad_quaternion);
  EXPECT_EQ(err("left;phone;status:screen=maybe"), PacketError::bad_status);
  EXPECT_EQ(err("left;phone;status:colour=red"), PacketError::bad_status);
  EXPECT_EQ(err("left;phone;status:uwb=-1"), PacketError::out_of_range);
  EXPECT_EQ(err("left;phone;status:uwb=5000"), PacketError::out_of_range);
  EXPECT_EQ(err("left;phone;status:t=1e300"), PacketError::out_of_range);
  // Finite as a double, infinite as the model's float32 input: the issue-28 datagram that stopped `live`.
  EXPECT_EQ(err("left;watch:1 2 1e60 0 0 0 0 0 1"), PacketError::out_of_range);
  EXPECT_EQ(err("left;watch:1 2 0 0 -1001 0 0 0 1"), PacketError::out_of_range);
  EXPECT_EQ(err("left;watch:-1 2 0 0 0 0 0 0 1"), PacketError::out_of_range);
  EXPECT_EQ(err("left;watch:1 1e11 0 0 0 0 0 0 1"), PacketError::out_of_range);
  EXPECT_EQ(err("left;watch:1 2 0 0 0 0 0 0 1 0 0 1e9"), PacketError::out_of_range);
  EXPECT_EQ(err("left;watch:1 2 999 -999 0 0 0 0 1 3 -3 1"), PacketError::none);  // the bounds themselves pass
  EXPECT_EQ(err("left;phone;status:t=nan"), PacketError::not_finite);
  EXPECT_EQ(err("left;phone;nonsense:1"), PacketError::no_header);
  for (int e = 0; e < kPacketErrorKinds; ++e) EXPECT_STRNE(packet_error_name(static_cast<PacketError>(e)), "unknown");
}

// The official receiver turns the headphone app's readings into the phone's axes (Euler xyz (x, y, z) →
// (−x, z, y); acceleration likewise). Expected values from scipy's Rotation as that receiver uses it.
TEST(Packet, EarbudsAxesAsTheOfficialReceiverFixesThem) {
  ImuPacket p;
  p.orientation = Eigen::Quaterniond(0.79742169, 0.25130195, -0.13286839, 0.53227058);  // euler xyz (0.3, −0.5, 1.1)
  p.acceleration = Eigen::Vector3d(1, 2, 3);
  earbuds_to_phone_axes(p);
  const Eigen::Quaterniond want(0.83607084, 0.0044237, 0.53227058, -0.13286839);
  EXPECT_NEAR(std::abs(p.orientation.dot(want)), 1.0, 1e-7);
  EXPECT_TRUE(p.acceleration.isApprox(Eigen::Vector3d(-1, 3, 2)));
  // Angles outside Eigen's Euler ranges: scipy's decomposition (middle angle in [−π/2, π/2]) decides.
  const std::pair<Eigen::Quaterniond, Eigen::Quaterniond> cases[] = {
      {{0.56329283, -0.08236551, -0.79897824, -0.19378051}, {-0.50057192, -0.27112847, -0.19378051, -0.79897824}},
      {{0.08615199, -0.63909681, 0.08364363, 0.75969523}, {0.02191837, -0.64450484, 0.75969523, 0.08364363}}};
  for (const auto& [in, out] : cases) {
    ImuPacket e;
    e.orientation = in;
    earbuds_to_phone_axes(e);
    EXPECT_NEAR(std::abs(e.orientation.dot(out)), 1.0, 1e-7);
  }
  // The inverse, for replays: any orientation survives the round trip.
  for (int k = 0; k < 200; ++k) {
    ImuPacket r;
    r.orientation = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.031 * k * k, Eigen::Vector3d(std::sin(k), std::cos(3 * k), 0.5).normalized()));
    r.acceleration = Eigen::Vector3d(k, -2.0 * k, 0.5);
    ImuPacket e = r;
    phone_to_earbuds_axes(e);
    earbuds_to_phone_axes(e);
    EXPECT_NEAR(std::abs(e.orientation.dot(r.orientation)), 1.0, 1e-9) << k;
    EXPECT_TRUE(e.acceleration.isApprox(r.acceleration)) << k;
  }
}

TEST(Packet, FormattedDatagramsParseBack) {
  ImuPacket p;
  p.side = Side::right;
  p.device = DeviceKind::watch;
  p.unix_time = 1702000000.25;
  p.sensor_time = 12.5;
  p.acceleration = {0.5, -9.81, 1e-3};
  p.orientation = Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized();
  const ParseResult r = parse_packet(imu_datagram(p));
  ASSERT_TRUE(r.packet) << imu_datagram(p);
  EXPECT_EQ(r.packet->imu.side, Side::right);
  EXPECT_EQ(r.packet->imu.device, DeviceKind::watch);
  EXPECT_NEAR(r.packet->imu.unix_time, p.unix_time, 1e-6);
  EXPECT_NEAR(r.packet->imu.sensor_time, 12.5, 1e-6);
  EXPECT_LT((r.packet->imu.acceleration - p.acceleration).norm(), 1e-7);
  EXPECT_LT(r.packet->imu.orientation.angularDistance(p.orientation), 1e-7);
  StatusPacket s;
  s.side = Side::left;
  s.device = DeviceKind::phone;
  s.screen_on = false;
  s.proximity_near = true;
  s.uwb_m = 0.375;
  const std::string d = status_datagram(s);
  EXPECT_EQ(d, "left;phone;status: screen=off proximity=near uwb=0.3750");
  const ParseResult q = parse_packet(d);
  ASSERT_TRUE(q.packet) << d;
  EXPECT_EQ(q.packet->kind, Packet::Kind::status);
  EXPECT_EQ(q.packet->status.screen_on, false);
  EXPECT_EQ(q.packet->status.proximity_near, true);
  EXPECT_FALSE(q.packet->status.in_call);
  EXPECT_NEAR(*q.packet->status.uwb_m, 0.375, 1e-9);
}

}  // namespace
}  // namespace imuposer
