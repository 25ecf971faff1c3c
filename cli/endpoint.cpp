#include "endpoint.h"

#include <netdb.h>

#include <cstring>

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

}  // namespace imuposer::cli
