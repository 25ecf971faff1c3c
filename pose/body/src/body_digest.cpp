#include "imuposer/body/body_digest.h"

#include "imuposer/core/digest.h"

namespace imuposer {
namespace {

void digest_sparse(Digest& d, const SparseRows& m) {
  SparseRows c = m;
  c.makeCompressed();
  const Eigen::Index dims[2] = {c.rows(), c.cols()};
  d.bytes(dims, sizeof dims);
  d.bytes(c.valuePtr(), sizeof(double) * c.nonZeros());
  d.bytes(c.innerIndexPtr(), sizeof(int) * c.nonZeros());
  d.bytes(c.outerIndexPtr(), sizeof(int) * (c.outerSize() + 1));
}

}  // namespace

std::string body_digest(const BodyModel& b) {
  Digest d;
  const Eigen::Index dims[4] = {b.v_template.rows(), b.faces.rows(), b.shape_dirs.cols(), b.pose_dirs.cols()};
  d.bytes(dims, sizeof dims);
  d.bytes(b.v_template.data(), sizeof(double) * b.v_template.size());
  d.bytes(b.faces.data(), sizeof(int) * b.faces.size());
  digest_sparse(d, b.joint_regressor);
  digest_sparse(d, b.skinning_weights);
  d.bytes(b.parents.data(), sizeof(int) * b.parents.size());
  d.bytes(b.shape_dirs.data(), sizeof(double) * b.shape_dirs.size());
  d.bytes(b.pose_dirs.data(), sizeof(double) * b.pose_dirs.size());
  for (const auto& [site, vertex] : b.sites) {
    d.text(site);
    d.number(vertex);
  }
  return d.hex();
}

}  // namespace imuposer
