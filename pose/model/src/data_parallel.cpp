#include "data_parallel.h"

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <glog/logging.h>

#include <chrono>
#include <stdexcept>

#include "imuposer/core/error.h"

namespace imuposer {

struct DataParallel::Impl {
  c10::intrusive_ptr<c10d::TCPStore> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
  std::string master;
};

DataParallel::DataParallel(int rank, int world, const std::string& master, double timeout_s,
                           double collective_timeout_s)
    : impl_(std::make_unique<Impl>()), rank_(rank), world_(world) {
  const std::size_t colon = master.rfind(':');
  if (colon == std::string::npos || colon == 0) throw InputError("--master '" + master + "': expected HOST:PORT");
  const std::string host = master.substr(0, colon);
  int port = 0;
  try {
    port = std::stoi(master.substr(colon + 1));
  } catch (const std::exception&) {
  }
  if (port < 1 || port > 65535) throw InputError("--master '" + master + "': the port must be 1–65535");
  impl_->master = master;
  // c10d reports connection retries and peers lost through glog on stderr; the one line this throws says it.
  FLAGS_minloglevel = google::GLOG_FATAL;
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<std::uint16_t>(port);
    so.isServer = rank == 0;
    so.numWorkers = static_cast<std::size_t>(world);
    so.waitWorkers = true;
    so.timeout = timeout;
    impl_->store = c10::make_intrusive<c10d::TCPStore>(host, so);
    auto options = c10d::ProcessGroupGloo::Options::create(
        std::chrono::milliseconds(static_cast<long long>(collective_timeout_s * 1000)));
    // Loopback masters (tests, one machine): the loopback device; else the interface this host's name
    // resolves to (a cluster node's).
    const bool loopback = host == "127.0.0.1" || host == "localhost" || host == "::1";
    options->devices.push_back(loopback ? c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1")
                                        : c10d::ProcessGroupGloo::createDefaultDevice());
    impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, rank, world, options);
  } catch (const std::exception& e) {
    std::string why = e.what();
    if (const std::size_t nl = why.find('\n'); nl != std::string::npos) why = why.substr(0, nl);
    throw InputError("--master " + master + ": the " + std::to_string(world) + " ranks did not meet within " +
                     std::to_string(static_cast<int>(timeout_s)) + " s (rank " + std::to_string(rank) + ": " + why + ")");
  }
}

DataParallel::~DataParallel() = default;

void DataParallel::sum(torch::Tensor& t) {
  std::vector<at::Tensor> tensors{t};
  try {
    impl_->group->allreduce(tensors)->wait();
  } catch (const std::exception& e) {
    std::string why = e.what();
    if (const std::size_t nl = why.find('\n'); nl != std::string::npos) why = why.substr(0, nl);
    throw InputError("training group at " + impl_->master + ": a rank stopped (rank " + std::to_string(rank_) +
                     " of " + std::to_string(world_) + " lost its peers: " + why + "); nothing more was written");
  }
}

}  // namespace imuposer
