#include "imuposer/body/rest_pose_alignment.h"

#include <array>
#include <stdexcept>

#include "imuposer/body/forward_kinematics.h"
#include "imuposer/body/imu_site_placement.h"
#include "imuposer/body/joint_regressor_fit.h"
#include "imuposer/body/skinning.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/rotation.h"

namespace imuposer {
namespace {

struct BoneTarget {
  int joint, child;
  Eigen::Vector3d direction;  // desired world direction of joint → child
};

Pose rest_alignment_pose(const std::vector<int>& parents, const Vertices& J) {
  const std::array<BoneTarget, 10> targets = {{{16, 18, Eigen::Vector3d::UnitX()},
                                               {17, 19, -Eigen::Vector3d::UnitX()},
                                               {18, 20, Eigen::Vector3d::UnitX()},
                                               {19, 21, -Eigen::Vector3d::UnitX()},
                                               {20, 22, Eigen::Vector3d::UnitX()},
                                               {21, 23, -Eigen::Vector3d::UnitX()},
                                               {1, 4, -Eigen::Vector3d::UnitY()},
                                               {2, 5, -Eigen::Vector3d::UnitY()},
                                               {4, 7, -Eigen::Vector3d::UnitY()},
                                               {5, 8, -Eigen::Vector3d::UnitY()}}};
  Pose pose = identity_pose(static_cast<int>(parents.size()));
  std::vector<Eigen::Matrix3d> G(parents.size(), Eigen::Matrix3d::Identity());
  for (std::size_t j = 0; j < parents.size(); ++j) {
    const Eigen::Matrix3d Gp = parents[j] < 0 ? Eigen::Matrix3d::Identity() : G[parents[j]];
    for (const auto& t : targets) {
      if (t.joint != static_cast<int>(j)) continue;
      const Eigen::Vector3d bone = (Gp * (J.row(t.child) - J.row(t.joint)).transpose()).normalized();
      const Eigen::Matrix3d world = rotation_between_directions(bone, t.direction);
      pose.rotations[j] = Gp.transpose() * world * Gp;
    }
    G[j] = Gp * pose.rotations[j];
  }
  return pose;
}

}  // namespace

void align_to_smpl_rest_pose(BodyModel& body) {
  if (body.joint_count() != kSmplJointCount)
    throw std::invalid_argument("align_to_smpl_rest_pose: body has " + std::to_string(body.joint_count()) +
                                " joints (expected 24)");
  const Vertices J = body.rest_joints();
  const Pose pose = rest_alignment_pose(body.parents, J);
  Vertices posed;
  GlobalPose global;
  Skinner(body).skin(pose, posed, global);
  if (body.shape_dirs.size() > 0) {
    // Rotate each vertex's shape offsets by the linear part of its blended skinning transform.
    for (int v = 0; v < body.vertex_count(); ++v) {
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
      for (SparseRows::InnerIterator it(body.skinning_weights, v); it; ++it)
        A += it.value() * global.rotations[it.col()];
      body.shape_dirs.middleRows(3 * v, 3) = A * body.shape_dirs.middleRows(3 * v, 3);
    }
  }
  body.v_template = posed;
  body.joint_regressor = fit_joint_regressor(body.v_template, body.skinning_weights, body.parents, global.joints);
}

void finish_imported_body(BodyModel& body, const std::string& what) {
  validate_body_model(body, what);
  align_to_smpl_rest_pose(body);
  body.sites = place_imu_sites(body.v_template, body.rest_joints());
  validate_body_model(body, what);
}

}  // namespace imuposer
