// Linear blend skinning with SMPL's shape and pose blend shapes.
//
// v'_i = Σ_j w_ij (G_j (ṽ_i − J_j)) + p_j, where ṽ_i = template + shape_dirs·β + pose_dirs·vec(R_k − I)
// (k ≥ 1) and (G_j, p_j) come from forward_kinematics. Both skinners precompute what does not change
// per frame, so posing a frame allocates nothing once `out` has its size.
#pragma once
#include <span>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/body/forward_kinematics.h"

namespace imuposer {

// Skins every vertex.
class Skinner {
 public:
  // `body` must outlive the skinner. `betas` may be shorter than the body's shape count (rest are 0).
  explicit Skinner(const BodyModel& body, const Eigen::VectorXd& betas = {});

  const Vertices& rest_joints() const { return rest_joints_; }
  const Vertices& rest_vertices() const { return rest_vertices_; }

  // Poses the whole mesh: `out` becomes #V × 3 (world, metres); `global` gets the joint transforms.
  void skin(const Pose& pose, Vertices& out, GlobalPose& global) const;
  Vertices skin(const Pose& pose) const;

 private:
  const BodyModel& body_;
  Vertices rest_joints_;
  Vertices rest_vertices_;
};

// Skins only chosen vertices (the IMU sites), without touching the rest of the mesh.
class SubsetSkinner {
 public:
  SubsetSkinner(const BodyModel& body, std::span<const int> vertex_ids, const Eigen::VectorXd& betas = {});

  // `out` becomes #ids × 3 (world, metres) in the order of `vertex_ids`.
  void skin(const Pose& pose, Vertices& out, GlobalPose& global) const;

 private:
  std::vector<int> parents_;
  Vertices rest_joints_;
  Vertices rest_;             // #ids × 3 shaped rest positions
  std::vector<int> offsets_;  // CSR row starts into joints_/weights_
  std::vector<int> joints_;
  std::vector<double> weights_;
  Eigen::MatrixXd pose_dirs_;  // (3·#ids) × (9(#J−1)), empty when the body has none
};

}  // namespace imuposer
