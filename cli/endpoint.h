// Socket addresses given on the command line ("HOST:PORT"), shared by `live` (UDP in/out, the HTTP view)
// and `live replay`.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <sys/socket.h>
#include <vector>

namespace imuposer::cli {

struct Endpoint {
  sockaddr_storage addr{};
  socklen_t len = 0;
};

// "HOST:PORT" (a numeric host, IPv4 or IPv6, or a name) → an address; InputError naming `flag` otherwise.
Endpoint parse_endpoint(const std::string& text, const std::string& flag);

// One entry of `live --allow`: ADDR[/BITS], an IPv4 or IPv6 network (no BITS: that one address).
struct AddressRange {
  int family = AF_INET;              // AF_INET or AF_INET6
  std::array<std::uint8_t, 16> net{};  // the first 4 (IPv4) or 16 bytes
  int bits = 32;
};
// "192.168.1.0/24,10.0.0.7,::1" → ranges; std::invalid_argument naming the entry otherwise (the host
// bits of ADDR must be zero: "192.168.1.5/24" is refused as a likely typo).
std::vector<AddressRange> parse_address_ranges(const std::string& text);
// Whether `from` (a datagram's source) lies in one of `ranges`; an IPv4-mapped IPv6 source
// (::ffff:a.b.c.d, on a socket bound to ::) is matched as its IPv4 address.
bool address_in(const std::vector<AddressRange>& ranges, const sockaddr_storage& from);

}  // namespace imuposer::cli
