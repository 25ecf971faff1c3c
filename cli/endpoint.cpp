#include "endpoint.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>

#include <charconv>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "imuposer/core/error.h"

namespace imuposer::cli {

Endpoint parse_endpoint(const std::string& text, const std::string& flag) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw InputError(flag + " " + text + ": expected HOST:PORT (e.g. 127.0.0.1:7777)");
  std::string host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  // A number 1–65535 (getaddrinfo would wrap 91636 to 26100, and take 0 or nothing as "any port").
  const bool digits = !port.empty() && port.size() <= 5 && port.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoi(port) < 1 || std::stoi(port) > 65535)
    throw InputError(flag + " " + text + ": the port must be a number 1–65535");
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;  // one entry per address (the address is the same for TCP)
  addrinfo* res = nullptr;
  if (getaddrinfo(host.c_str(), port.c_str(), &hints, &res) != 0 || !res)
    throw InputError(flag + " " + text + ": not an address");
  Endpoint e;
  std::memcpy(&e.addr, res->ai_addr, res->ai_addrlen);
  e.len = static_cast<socklen_t>(res->ai_addrlen);
  freeaddrinfo(res);
  return e;
}

namespace {
bool prefix_equal(const std::uint8_t* a, const std::uint8_t* b, int bits) {
  for (int i = 0; i < bits / 8; ++i)
    if (a[i] != b[i]) return false;
  if (bits % 8 == 0) return true;
  const auto mask = static_cast<std::uint8_t>(0xff << (8 - bits % 8));
  return (a[bits / 8] & mask) == (b[bits / 8] & mask);
}
}  // namespace

std::vector<AddressRange> parse_address_ranges(const std::string& text) {
  std::vector<AddressRange> out;
  std::stringstream list(text);
  for (std::string entry; std::getline(list, entry, ',');) {
    const auto bad = [&](const std::string& why) {
      return std::invalid_argument("'" + entry + "': " + why + " (expected ADDR[/BITS], e.g. 192.168.1.0/24)");
    };
    const std::size_t slash = entry.find('/');
    const std::string addr = entry.substr(0, slash);
    AddressRange r;
    if (inet_pton(AF_INET, addr.c_str(), r.net.data()) == 1) {
      r.family = AF_INET;
      r.bits = 32;
    } else if (inet_pton(AF_INET6, addr.c_str(), r.net.data()) == 1) {
      r.family = AF_INET6;
      r.bits = 128;
    } else {
      throw bad("not a numeric IPv4 or IPv6 address");
    }
    if (slash != std::string::npos) {
      const std::string b = entry.substr(slash + 1);
      int bits = -1;
      const auto [end, ec] = std::from_chars(b.data(), b.data() + b.size(), bits);
      if (b.empty() || ec != std::errc() || end != b.data() + b.size() || bits < 0 || bits > r.bits)
        throw bad("BITS must be 0–" + std::to_string(r.bits));
      r.bits = bits;
    }
    std::array<std::uint8_t, 16> masked{};
    for (int i = 0; i < r.bits / 8; ++i) masked[i] = r.net[i];
    if (r.bits % 8) masked[r.bits / 8] = static_cast<std::uint8_t>(r.net[r.bits / 8] & (0xff << (8 - r.bits % 8)));
    if (masked != r.net) throw bad("the address has bits set beyond /" + std::to_string(r.bits));
    out.push_back(r);
  }
  if (out.empty() || text.empty() || text.back() == ',') throw std::invalid_argument("'" + text + "': no addresses");
  return out;
}

bool address_in(const std::vector<AddressRange>& ranges, const sockaddr_storage& from) {
  std::uint8_t v4[4], v6[16];
  bool has4 = false, has6 = false;
  if (from.ss_family == AF_INET) {
    std::memcpy(v4, &reinterpret_cast<const sockaddr_in&>(from).sin_addr, 4);
    has4 = true;
  } else if (from.ss_family == AF_INET6) {
    const auto& a6 = reinterpret_cast<const sockaddr_in6&>(from).sin6_addr;
    std::memcpy(v6, &a6, 16);
    has6 = true;
    if (IN6_IS_ADDR_V4MAPPED(&a6)) {
      std::memcpy(v4, v6 + 12, 4);
      has4 = true;
    }
  }
  for (const AddressRange& r : ranges)
    if ((r.family == AF_INET && has4 && prefix_equal(r.net.data(), v4, r.bits)) ||
        (r.family == AF_INET6 && has6 && prefix_equal(r.net.data(), v6, r.bits)))
      return true;
  return false;
}

}  // namespace imuposer::cli
