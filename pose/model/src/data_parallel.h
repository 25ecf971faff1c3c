// Data-parallel training across processes (issue 30) through PyTorch's distributed engine: a c10d::TCPStore on
// the master (rank 0 serves it) for the rendezvous, c10d::ProcessGroupGloo for the collectives. Kept out of
// training.h: the c10d and Gloo headers are heavy and only training.cpp needs them.
#pragma once
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

namespace imuposer {

class DataParallel {
 public:
  // Joins the group of `world` ranks as `rank` at `master` ("HOST:PORT"; rank 0 listens there). InputError
  // naming the master when the group does not form within `timeout_s` (an unreachable or wrong master, a
  // rank that never came).
  // `collective_timeout_s`: how long one collective waits for a rank that is alive but slow (loading, rank
  // 0's checkpoint); a rank that dies closes its connections and is noticed at once.
  DataParallel(int rank, int world, const std::string& master, double timeout_s = 60,
               double collective_timeout_s = 1800);
  ~DataParallel();
  DataParallel(const DataParallel&) = delete;
  DataParallel& operator=(const DataParallel&) = delete;

  int rank() const { return rank_; }
  int world() const { return world_; }
  // Sums `t` (float32, contiguous) over the ranks, in place. InputError "rank K lost …" when a rank stopped
  // (its connection closed, or no answer within the timeout).
  void sum(torch::Tensor& t);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int rank_ = 0, world_ = 1;
};

}  // namespace imuposer
