// A body as an implicit surface: tapered limb and torso volumes (round cones, ellipsoids), each owned
// by one joint, blended by an exponential smooth minimum. f(p) < 0 inside, metres.
#pragma once
#include <Eigen/Core>

#include <vector>

namespace imuposer {

struct BodyVolume {
  enum class Kind { round_cone, ellipsoid } kind;
  Eigen::Vector3d a;      // round cone: first end; ellipsoid: centre
  Eigen::Vector3d b;      // round cone: second end; ellipsoid: half extents along x, y, z
  double ra = 0, rb = 0;  // round cone: radii at a and b
  int joint = 0;          // the joint whose bone this volume belongs to (skinning)
  int group = -1;         // volumes of one group (≥ 0) blend first, with that group's radius

  static BodyVolume cone(Eigen::Vector3d a, Eigen::Vector3d b, double ra, double rb, int joint);
  static BodyVolume ellipsoid(Eigen::Vector3d centre, Eigen::Vector3d half, int joint);
  // Signed distance (exact for round cones, a close bound for ellipsoids).
  double distance(const Eigen::Vector3d& p) const;
};

struct ImplicitBody {
  std::vector<BodyVolume> volumes;
  double blend = 0.012;             // smooth-minimum radius between groups and ungrouped volumes, metres
  std::vector<double> group_blend;  // radius within each group (a wide one makes a torso of several volumes smooth)

  // Blended field: within each group g, smin over its volumes with radius group_blend[g]; then smin
  // over the groups and ungrouped volumes with radius `blend`, where smin_k(d) = −k · ln Σ exp(−d_i / k).
  double value(const Eigen::Vector3d& p) const;
  // Central-difference gradient of value().
  Eigen::Vector3d gradient(const Eigen::Vector3d& p, double h = 1e-4) const;
  // Index of the volume nearest to p (smallest d_i; lowest index on ties).
  int nearest_volume(const Eigen::Vector3d& p) const;
};

}  // namespace imuposer
