// A stable 64-bit digest (FNV-1a) of a run's inputs: report items' stamps and the shards of sharded runs,
// which must tell the same inputs from different ones across processes and builds (std::hash is not
// stable across builds). Not cryptographic: it tells changes apart, it does not resist forgery.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

namespace imuposer {

struct Digest {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  }
  void text(const std::string& s) {
    bytes(s.data(), s.size());
    bytes("\0", 1);
  }
  void number(double v) { bytes(&v, sizeof v); }
  std::string hex() const {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
    return b;
  }
};

// A file as an input of a run: its path below `root` ('/'-separated), size and modification time (ns) —
// not its bytes (reading every motion in every shard would cost what the shard saves); "missing" if absent.
void digest_file_facts(Digest& d, const std::string& path, const std::string& root);

}  // namespace imuposer
