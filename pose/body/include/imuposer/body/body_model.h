// A body model in SMPL's schema. Every body (SMPL/SMPL-H files, the procedural default, MakeHuman,
// assimp rigged meshes) is converted into this, so everything downstream sees one thing.
//
// Units and frames: metres, Y up, the body faces +Z and its left side is +X (SMPL's frame); the
// template stands in SMPL's rest pose (T-pose, arms horizontal).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <map>
#include <string>
#include <vector>

namespace imuposer {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // #V × 3, metres
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;        // #F × 3, CCW seen from outside
using SparseRows = Eigen::SparseMatrix<double, Eigen::RowMajor>;

struct BodyModel {
  std::string name;                      // e.g. "imuposer-procedural", "SMPL"
  std::string licence;                   // licence of the geometry, shown by `body info`
  Vertices v_template;                   // #V × 3 rest-pose vertices
  Faces faces;                           // #F × 3 vertex indices
  SparseRows joint_regressor;            // #J × #V; joints = joint_regressor · vertices
  SparseRows skinning_weights;           // #V × #J; each row sums to 1
  std::vector<int> parents;              // #J; parents[0] = −1, parents[j] < j
  std::vector<std::string> joint_names;  // #J
  Eigen::MatrixXd shape_dirs;  // (3·#V) × #B, row 3v+c: offset of vertex v, axis c per unit beta; may be empty
  std::vector<std::string> shape_names;  // #B names of the betas (may be empty: unnamed)
  Eigen::MatrixXd pose_dirs;  // (3·#V) × (9·(#J−1)) SMPL pose blend shapes over (R_j − I), j ≥ 1; may be empty
  std::map<std::string, int> sites;  // IMU site name (lw rw lp rp h pelvis) → vertex index

  int vertex_count() const { return static_cast<int>(v_template.rows()); }
  int joint_count() const { return static_cast<int>(parents.size()); }
  int shape_count() const { return static_cast<int>(shape_dirs.cols()); }
  bool has_pose_dirs() const { return pose_dirs.size() > 0; }

  // Rest-pose joint positions (#J × 3) for shape `betas` (empty = mean shape).
  Vertices rest_joints(const Eigen::VectorXd& betas = {}) const;
  // Rest-pose vertices for shape `betas` (empty = mean shape).
  Vertices shaped_vertices(const Eigen::VectorXd& betas = {}) const;
  // Height of the rest-pose mesh along Y (metres).
  double height() const;
};

// Checks every invariant above; throws InputError "WHAT: ..." naming the first violation
// (index out of range, weights not summing to 1, a bad parent, NaN, mismatched sizes).
void validate_body_model(const BodyModel& body, const std::string& what);

// The index of the joint named `name`, or −1.
int joint_index(const BodyModel& body, const std::string& name);

}  // namespace imuposer
