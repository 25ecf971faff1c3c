// Progress on stderr for long commands: a bar on terminals, a plain line every tenth item otherwise
// (logs stay readable). `frames` is the work done so far, for a rate (< 0: items alone).
#pragma once
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

namespace imuposer::cli {

class Progress {
 public:
  Progress(std::string command, std::string items) : command_(std::move(command)), items_(std::move(items)) {}

  void operator()(int done, int total, long frames) const {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double left = done > 0 ? s / done * (total - done) : 0;
    const bool items_only = frames < 0;
    if (items_only) frames = done;
    const double rate = frames / std::max(s, 1e-9);
    const char* unit = items_only ? items_.c_str() : "frames";
    if (tty_) {
      const int width = 30, fill = total > 0 ? width * done / total : width;
      std::fprintf(stderr, "\r[%.*s%*s] %d/%d %s, %.0f %s/s, %.0f s left ", fill, "##############################",
                   width - fill, "", done, total, items_.c_str(), rate, unit, left);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (done == total || done % 10 == 0) {
      std::fprintf(stderr, "%s: %d/%d %s, %ld %s, %.0f %s/s, %.0f s left\n", command_.c_str(), done, total,
                   items_.c_str(), frames, unit, rate, unit, left);
    }
  }

 private:
  std::string command_, items_;
  bool tty_ = ::isatty(STDERR_FILENO);
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace imuposer::cli
