#include "live_view.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <span>
#include <sstream>
#include <sys/socket.h>

#include "endpoint.h"
#include "imuposer/core/embedded_file.h"
#include "imuposer/core/error.h"

#ifdef IMUPOSER_LIVE_VIEW_PATH
IMUPOSER_EMBED_FILE_ASM(imuposer_live_view_page, IMUPOSER_LIVE_VIEW_PATH)
#endif

namespace imuposer::cli {

namespace {

constexpr std::size_t kMaxRequestBytes = 8192;
// An events client further behind than this misses events until it catches up (about 2 s of ticks).
constexpr std::size_t kMaxPendingBytes = 64 * 1024;

std::string_view page() {
#ifdef IMUPOSER_LIVE_VIEW_PATH
  const std::span<const std::uint8_t> b = IMUPOSER_EMBEDDED_SPAN(imuposer_live_view_page);
  return {reinterpret_cast<const char*>(b.data()), b.size()};
#else
  return "<!doctype html><p>This build has no live view page (assets/live/view.html).</p>";
#endif
}

std::string response(const char* status, const char* type, std::string_view body, bool head = false) {
  std::ostringstream o;
  o << "HTTP/1.1 " << status << "\r\nContent-Type: " << type << "\r\nContent-Length: " << body.size()
    << "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n";
  if (!head) o << body;
  return o.str();
}

}  // namespace

LiveView::LiveView(const std::string& host_port, const std::string& flag, std::string body_json)
    : address_(host_port), body_json_(std::move(body_json)) {
  const Endpoint e = parse_endpoint(host_port, flag);
  listen_fd_ = ::socket(e.addr.ss_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0)
    throw InputError(flag + " " + host_port + ": cannot open a TCP socket (" + std::strerror(errno) + ")");
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);  // restart while old sockets linger
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&e.addr), e.len) != 0 || ::listen(listen_fd_, 16) != 0) {
    const int err = errno;
    ::close(listen_fd_);
    throw InputError(flag + " " + host_port +
                     (err == EADDRINUSE ? ": in use (another program serves there)"
                                        : std::string(": cannot be bound (") + std::strerror(err) + ")"));
  }
}

LiveView::~LiveView() {
  for (const Client& c : clients_) ::close(c.fd);
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void LiveView::publish(const std::string& json_line) {
  std::string event = "data: " + json_line;  // one line (JSON has no raw newline) ending in "\n"
  if (event.empty() || event.back() != '\n') event += '\n';
  event += '\n';
  for (Client& c : clients_) {
    if (!c.events || c.closing) continue;
    if (c.out.size() > kMaxPendingBytes) {
      ++dropped_;
      continue;
    }
    c.out += event;
    write_some(c);
  }
}

void LiveView::write_some(Client& c) {
  if (c.out.empty()) return;
  if (c.behind_since == std::chrono::steady_clock::time_point{}) c.behind_since = std::chrono::steady_clock::now();
  while (!c.out.empty()) {
    const ssize_t n = ::send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      c.out.erase(0, static_cast<std::size_t>(n));
      if (c.out.empty()) c.behind_since = {};
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
    c.out.clear();  // the peer is gone
    c.closing = true;
    c.events = false;
    return;
  }
}

void LiveView::on_request(Client& c) {
  ++requests_;
  const std::string line = c.in.substr(0, c.in.find("\r\n"));
  std::istringstream words(line);
  std::string method, target, version;
  words >> method >> target >> version;
  c.closing = true;  // after this response (events: when the peer goes)
  const bool head = method == "HEAD";
  if (version.rfind("HTTP/1.", 0) != 0) {
    c.out = response("400 Bad Request", "text/plain", "not an HTTP/1 request\n");
    return;
  }
  if (method != "GET" && !head) {
    c.out = response("405 Method Not Allowed", "text/plain", "only GET\n");
    return;
  }
  target = target.substr(0, target.find('?'));
  if (target == "/" || target == "/index.html") {
    c.out = response("200 OK", "text/html; charset=utf-8", page(), head);
  } else if (target == "/body.json") {
    c.out = response("200 OK", "application/json", body_json_, head);
  } else if (target == "/events") {
    c.out =
        "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n"
        "Connection: keep-alive\r\n\r\n";
    if (!head) c.out += "retry: 1000\n\n";
    c.events = !head;
    c.closing = head;
  } else {
    c.out = response("404 Not Found", "text/plain", "not here: / (the view), /body.json, /events\n", head);
  }
}

void LiveView::service(int wait_ms) {
  std::vector<pollfd> polls{{listen_fd_, POLLIN, 0}};
  for (const Client& c : clients_)
    polls.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
  if (::poll(polls.data(), polls.size(), wait_ms) < 0) return;
  for (std::size_t i = 1; i < polls.size(); ++i) {
    Client& c = clients_[i - 1];
    if (polls[i].revents & (POLLIN | POLLHUP | POLLERR)) {
      char buf[4096];
      for (;;) {
        const ssize_t n = ::recv(c.fd, buf, sizeof buf, MSG_DONTWAIT);
        if (n > 0) {
          if (c.events || c.closing) continue;  // nothing more is read once a request is answered
          c.in.append(buf, static_cast<std::size_t>(n));
          const std::size_t end = std::min(c.in.find("\r\n\r\n"), c.in.find("\n\n"));
          if (end != std::string::npos && end <= kMaxRequestBytes) {
            on_request(c);
          } else if (c.in.size() > kMaxRequestBytes) {
            ++requests_;
            c.out = response("431 Request Header Fields Too Large", "text/plain", "request head over 8 KiB\n");
            c.closing = true;
          }
          continue;
        }
        if (n == 0 && !c.events && c.closing) break;  // half-closed after its request: the answer still goes out
        if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {  // hung up
          c.out.clear();
          c.events = false;
          c.closing = true;
        }
        break;
      }
    }
    write_some(c);
  }
  // Closed: answered and written, gone, silent without a request, or reading too slowly.
  const auto now = std::chrono::steady_clock::now();
  const std::chrono::steady_clock::time_point never{};
  for (Client& c : clients_) {
    if (!c.events && !c.closing && now - c.since > kRequestTimeout) c.closing = true;
    if (c.behind_since != never && now - c.behind_since > kSlowReaderTimeout) {  // its slot goes to others
      c.events = false;
      c.closing = true;
      c.out.clear();
    }
  }
  for (std::size_t i = clients_.size(); i-- > 0;)
    if (clients_[i].closing && !clients_[i].events && clients_[i].out.empty()) {
      ::shutdown(clients_[i].fd, SHUT_WR);
      ::close(clients_[i].fd);
      clients_.erase(clients_.begin() + static_cast<long>(i));
    }
  if (polls[0].revents & POLLIN) {
    for (;;) {
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) break;
      if (static_cast<int>(clients_.size()) >= kMaxClients && !evict_one()) {
        const std::string busy = response("503 Service Unavailable", "text/plain", "too many viewers\n");
        (void)!::send(fd, busy.data(), busy.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        char discard[4096];  // a request already here, unread, would turn the close into a reset
        while (::recv(fd, discard, sizeof discard, MSG_DONTWAIT) > 0) {
        }
        ::shutdown(fd, SHUT_WR);
        ::close(fd);
        continue;
      }
      const int sndbuf = 64 * 1024;  // a stalled viewer is found in seconds, not after megabytes of kernel buffer
      ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
      clients_.push_back(Client{fd, {}, {}, false, false, std::chrono::steady_clock::now(), {}});
    }
  }
}

bool LiveView::evict_one() {
  std::size_t pick = clients_.size();
  for (std::size_t i = 0; i < clients_.size(); ++i)  // the oldest without a request
    if (!clients_[i].events && !clients_[i].closing && (pick == clients_.size() || clients_[i].since < clients_[pick].since))
      pick = i;
  if (pick == clients_.size())  // else the events client furthest behind
    for (std::size_t i = 0; i < clients_.size(); ++i)
      if (clients_[i].events && !clients_[i].out.empty() &&
          (pick == clients_.size() || clients_[i].out.size() > clients_[pick].out.size()))
        pick = i;
  if (pick == clients_.size())  // else one that is closing (answered, its answer still queued)
    for (std::size_t i = 0; i < clients_.size() && pick == clients_.size(); ++i)
      if (clients_[i].closing && !clients_[i].events) pick = i;
  if (pick == clients_.size()) return false;
  ::close(clients_[pick].fd);
  clients_.erase(clients_.begin() + static_cast<long>(pick));
  ++evicted_;
  return true;
}

}  // namespace imuposer::cli
