// Socket addresses given on the command line ("HOST:PORT"), shared by `live` (UDP in/out, the HTTP view)
// and `live replay`.
#pragma once
#include <string>
#include <sys/socket.h>

namespace imuposer::cli {

struct Endpoint {
  sockaddr_storage addr{};
  socklen_t len = 0;
};

// "HOST:PORT" (a numeric host, IPv4 or IPv6, or a name) → an address; InputError naming `flag` otherwise.
Endpoint parse_endpoint(const std::string& text, const std::string& flag);

}  // namespace imuposer::cli
