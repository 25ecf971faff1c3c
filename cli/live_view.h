// The live mode's browser view: a small HTTP server, non-blocking, serviced from the live loop (no thread).
//   GET /            the page (assets/live/view.html, embedded): a canvas drawing the skeleton from the front
//                    and the side, the locations and which device feeds each
//   GET /body.json   {"parents": 24 ints, "rest_joints": 24 × [x, y, z] metres, Y up, the body facing +Z}
//   GET /events      server-sent events: one `data: <the tick's JSON line>` per tick (cli/live.cpp's json_line:
//                    tick, t, locations, feeds, pose = 24 axis-angles, SMPL order, local)
// Anything else: 404; a method other than GET/HEAD: 405; a request head over 8 KiB: 431. A connection that
// sends no complete request head within kRequestTimeout is closed, and so is an events client whose queue
// has not emptied for kSlowReaderTimeout (a viewer drains each event in milliseconds; one reading 2 KB every
// few seconds is not watching). With kMaxClients connections open, a new one takes the slot of the oldest
// that has sent no request yet, else of the events client furthest behind; only when every slot is a viewer
// that keeps up is it refused (503). A client that reads too slowly misses events (counted) instead of
// holding memory; one that hangs up is dropped. Never throws after construction.
#pragma once
#include <poll.h>

#include <chrono>
#include <string>
#include <vector>

namespace imuposer::cli {

class LiveView {
 public:
  static constexpr int kMaxClients = 32;
  static constexpr std::chrono::seconds kRequestTimeout{3}, kSlowReaderTimeout{5};
  // Listens on HOST:PORT (TCP); InputError naming `flag` when that fails (in use, not an address).
  LiveView(const std::string& host_port, const std::string& flag, std::string body_json);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  // Accepts, reads requests and writes what is pending; waits at most `wait_ms` for something to do.
  void service(int wait_ms);
  // Queues one event for every /events client.
  void publish(const std::string& json_line);

  long requests() const { return requests_; }
  long events_dropped() const { return dropped_; }
  long evicted() const { return evicted_; }  // connections closed to make room for new ones
  const std::string& address() const { return address_; }

 private:
  struct Client {
    int fd = -1;
    std::string in, out;
    bool events = false, closing = false;
    std::chrono::steady_clock::time_point since;         // connected
    std::chrono::steady_clock::time_point behind_since;  // its queue non-empty since (zero: empty)
  };
  void on_request(Client& c);
  void write_some(Client& c);
  // Frees a slot for a new connection (see above); false when every client is a viewer keeping up.
  bool evict_one();
  long evicted_ = 0;
  int listen_fd_ = -1;
  std::string address_, body_json_;
  std::vector<Client> clients_;
  long requests_ = 0, dropped_ = 0;
};

}  // namespace imuposer::cli
