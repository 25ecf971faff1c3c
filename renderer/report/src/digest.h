// A report item's input stamp: a stable digest of what it was made from (std::hash is not stable across
// builds), so that a rerun redoes exactly the items whose inputs changed.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

// FNV-1a, 64 bit.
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

inline void digest_motion(Digest& d, const Motion& m) {
  d.number(m.fps);
  for (const Pose& p : m.frames) {
    for (const Eigen::Matrix3d& r : p.rotations) d.bytes(r.data(), sizeof(double) * 9);
    d.bytes(p.translation.data(), sizeof(double) * 3);
  }
}

inline void digest_sparse(Digest& d, const SparseRows& m) {
  SparseRows c = m;
  c.makeCompressed();
  const Eigen::Index dims[2] = {c.rows(), c.cols()};
  d.bytes(dims, sizeof dims);
  d.bytes(c.valuePtr(), sizeof(double) * c.nonZeros());
  d.bytes(c.innerIndexPtr(), sizeof(int) * c.nonZeros());
  d.bytes(c.outerIndexPtr(), sizeof(int) * (c.outerSize() + 1));
}

}  // namespace imuposer
