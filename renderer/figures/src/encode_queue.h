// The video commands' encoder thread: frames handed from the drawing thread to an encoding one, so that
// drawing the next frame overlaps encoding this one.
#pragma once
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "imuposer/core/image.h"
#include "imuposer/video/video_writer.h"

namespace imuposer {

// Frames handed from the drawing thread to an encoding thread (at most `capacity` waiting), so that
// rendering the next frame overlaps encoding this one. The first encoder error is kept and rethrown.
class EncodeQueue {
 public:
  EncodeQueue(VideoWriter& writer, std::size_t capacity)
      : writer_(writer), capacity_(capacity), thread_([this] { run(); }) {}
  ~EncodeQueue() {  // on unwinding (push rethrew, or drawing threw): join, and drop the error kept
    try {
      close();
    } catch (...) {
    }
  }

  void push(Image frame) {
    std::unique_lock lock(m_);
    space_.wait(lock, [&] { return queue_.size() < capacity_ || error_; });
    if (error_) std::rethrow_exception(error_);
    queue_.push_back(std::move(frame));
    ready_.notify_one();
  }
  // Waits for every frame to be encoded; rethrows the encoder's error.
  void close() {
    {
      std::lock_guard lock(m_);
      closed_ = true;
      ready_.notify_one();
    }
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  void run() {
    for (;;) {
      Image frame;
      {
        std::unique_lock lock(m_);
        ready_.wait(lock, [&] { return !queue_.empty() || closed_; });
        if (queue_.empty()) return;
        frame = std::move(queue_.front());
        queue_.pop_front();
        space_.notify_one();
      }
      try {
        writer_.write(frame);
      } catch (...) {
        std::lock_guard lock(m_);
        error_ = std::current_exception();
        space_.notify_one();
        return;
      }
    }
  }

  VideoWriter& writer_;
  std::size_t capacity_;
  std::mutex m_;
  std::condition_variable ready_, space_;
  std::deque<Image> queue_;
  bool closed_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace imuposer
