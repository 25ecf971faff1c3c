#include "imuposer/body/skinning.h"

#include <stdexcept>

namespace imuposer {
namespace {

// SMPL's pose feature: vec(R_k − I) row-major for joints k ≥ 1.
Eigen::VectorXd pose_feature(const Pose& pose) {
  const int J = static_cast<int>(pose.rotations.size());
  Eigen::VectorXd f(9 * (J - 1));
  for (int k = 1; k < J; ++k)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f[9 * (k - 1) + 3 * r + c] = pose.rotations[k](r, c) - (r == c ? 1.0 : 0.0);
  return f;
}

// Per-joint skinning transforms: x' = A_j x + b_j with A_j = G_j, b_j = p_j − G_j J_j.
struct JointTransforms {
  std::vector<Eigen::Matrix<double, 3, 4>> m;
  void build(const GlobalPose& g, const Vertices& rest_joints) {
    m.resize(g.rotations.size());
    for (std::size_t j = 0; j < m.size(); ++j) {
      m[j].leftCols<3>() = g.rotations[j];
      m[j].col(3) = g.joints.row(j).transpose() - g.rotations[j] * rest_joints.row(j).transpose();
    }
  }
};

// Blends the transforms of one vertex's joints and applies them to `x`.
inline Eigen::Vector3d blend(const JointTransforms& t, const int* joints, const double* weights, int n,
                             const Eigen::Vector3d& x) {
  Eigen::Matrix<double, 3, 4> a = weights[0] * t.m[joints[0]];
  for (int k = 1; k < n; ++k) a.noalias() += weights[k] * t.m[joints[k]];
  return a.leftCols<3>() * x + a.col(3);
}

void check_pose(const Pose& pose, std::size_t J) {
  if (pose.rotations.size() != J)
    throw std::invalid_argument("skin: pose has " + std::to_string(pose.rotations.size()) + " rotations for " +
                                std::to_string(J) + " joints");
}

}  // namespace

Skinner::Skinner(const BodyModel& body, const Eigen::VectorXd& betas)
    : body_(body), rest_joints_(body.rest_joints(betas)), rest_vertices_(body.shaped_vertices(betas)) {}

void Skinner::skin(const Pose& pose, Vertices& out, GlobalPose& global) const {
  check_pose(pose, body_.parents.size());
  forward_kinematics(body_.parents, rest_joints_, pose, global);
  thread_local JointTransforms t;
  t.build(global, rest_joints_);
  const Eigen::Index V = rest_vertices_.rows();
  out.resize(V, 3);
  const SparseRows& w = body_.skinning_weights;
  const int* outer = w.outerIndexPtr();
  const int* inner = w.innerIndexPtr();
  const double* val = w.valuePtr();
  if (body_.has_pose_dirs()) {
    const Eigen::VectorXd offsets = body_.pose_dirs * pose_feature(pose);
    for (Eigen::Index v = 0; v < V; ++v) {
      const Eigen::Vector3d x = rest_vertices_.row(v).transpose() + offsets.segment<3>(3 * v);
      out.row(v) = blend(t, inner + outer[v], val + outer[v], outer[v + 1] - outer[v], x).transpose();
    }
  } else {
    for (Eigen::Index v = 0; v < V; ++v)
      out.row(v) =
          blend(t, inner + outer[v], val + outer[v], outer[v + 1] - outer[v], rest_vertices_.row(v).transpose())
              .transpose();
  }
}

Vertices Skinner::skin(const Pose& pose) const {
  Vertices out;
  GlobalPose g;
  skin(pose, out, g);
  return out;
}

SubsetSkinner::SubsetSkinner(const BodyModel& body, std::span<const int> ids, const Eigen::VectorXd& betas)
    : parents_(body.parents), rest_joints_(body.rest_joints(betas)) {
  const Vertices shaped = body.shaped_vertices(betas);
  const Eigen::Index n = static_cast<Eigen::Index>(ids.size());
  rest_.resize(n, 3);
  offsets_.push_back(0);
  if (body.has_pose_dirs()) pose_dirs_.resize(3 * n, body.pose_dirs.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    const int v = ids[i];
    if (v < 0 || v >= body.vertex_count())
      throw std::invalid_argument("SubsetSkinner: vertex " + std::to_string(v) + " out of range");
    rest_.row(i) = shaped.row(v);
    for (SparseRows::InnerIterator it(body.skinning_weights, v); it; ++it) {
      joints_.push_back(static_cast<int>(it.col()));
      weights_.push_back(it.value());
    }
    offsets_.push_back(static_cast<int>(joints_.size()));
    if (body.has_pose_dirs()) pose_dirs_.middleRows(3 * i, 3) = body.pose_dirs.middleRows(3 * v, 3);
  }
}

void SubsetSkinner::skin(const Pose& pose, Vertices& out, GlobalPose& global) const {
  check_pose(pose, parents_.size());
  forward_kinematics(parents_, rest_joints_, pose, global);
  thread_local JointTransforms t;
  t.build(global, rest_joints_);
  const Eigen::Index n = rest_.rows();
  out.resize(n, 3);
  Eigen::VectorXd offsets;
  if (pose_dirs_.size() > 0) offsets = pose_dirs_ * pose_feature(pose);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Vector3d x = rest_.row(i).transpose();
    if (offsets.size() > 0) x += offsets.segment<3>(3 * i);
    const int b = offsets_[i];
    out.row(i) = blend(t, joints_.data() + b, weights_.data() + b, offsets_[i + 1] - b, x).transpose();
  }
}

}  // namespace imuposer
