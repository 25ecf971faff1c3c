#include "imuposer/body/body_model.h"

#include <cmath>

#include "imuposer/core/error.h"

namespace imuposer {

Vertices BodyModel::shaped_vertices(const Eigen::VectorXd& betas) const {
  Vertices v = v_template;
  if (betas.size() == 0 || shape_dirs.size() == 0) return v;
  const Eigen::Index nb = std::min<Eigen::Index>(betas.size(), shape_dirs.cols());
  const Eigen::VectorXd offset = shape_dirs.leftCols(nb) * betas.head(nb);
  v += Eigen::Map<const Vertices>(offset.data(), v.rows(), 3);
  return v;
}

Vertices BodyModel::rest_joints(const Eigen::VectorXd& betas) const {
  return joint_regressor * shaped_vertices(betas);
}

double BodyModel::height() const {
  if (v_template.rows() == 0) return 0.0;
  return v_template.col(1).maxCoeff() - v_template.col(1).minCoeff();
}

int joint_index(const BodyModel& body, const std::string& name) {
  for (int j = 0; j < body.joint_count(); ++j)
    if (body.joint_names[j] == name) return j;
  return -1;
}

void validate_body_model(const BodyModel& b, const std::string& what) {
  auto fail = [&](const std::string& m) { throw InputError(what + ": " + m); };
  const int V = b.vertex_count(), J = b.joint_count();
  if (V < 4) fail("body has " + std::to_string(V) + " vertices (expected at least 4)");
  if (!b.v_template.allFinite()) fail("v_template holds NaN or infinite values");
  if (b.faces.rows() == 0) fail("body has no faces");
  if (b.faces.size() > 0 && (b.faces.minCoeff() < 0 || b.faces.maxCoeff() >= V))
    fail("face vertex index out of range (expected 0.." + std::to_string(V - 1) + ")");
  if (J < 1) fail("body has no joints");
  if (b.parents[0] != -1) fail("joint 0 must be the root (parent −1)");
  for (int j = 1; j < J; ++j)
    if (b.parents[j] < 0 || b.parents[j] >= j)
      fail("parent of joint " + std::to_string(j) + " is " + std::to_string(b.parents[j]) +
           " (expected a joint before it)");
  if (static_cast<int>(b.joint_names.size()) != J)
    fail("has " + std::to_string(b.joint_names.size()) + " joint names for " + std::to_string(J) + " joints");
  if (b.joint_regressor.rows() != J || b.joint_regressor.cols() != V)
    fail("joint regressor is " + std::to_string(b.joint_regressor.rows()) + "×" +
         std::to_string(b.joint_regressor.cols()) + " (expected " + std::to_string(J) + "×" + std::to_string(V) + ")");
  if (b.skinning_weights.rows() != V || b.skinning_weights.cols() != J)
    fail("skinning weights are " + std::to_string(b.skinning_weights.rows()) + "×" +
         std::to_string(b.skinning_weights.cols()) + " (expected " + std::to_string(V) + "×" + std::to_string(J) + ")");
  for (int v = 0; v < V; ++v) {
    double sum = 0;
    for (SparseRows::InnerIterator it(b.skinning_weights, v); it; ++it) {
      if (!std::isfinite(it.value())) fail("skinning weight of vertex " + std::to_string(v) + " is not finite");
      sum += it.value();
    }
    if (std::abs(sum - 1.0) > 1e-3)
      fail("skinning weights of vertex " + std::to_string(v) + " sum to " + std::to_string(sum) + " (expected 1)");
  }
  if (b.shape_dirs.size() > 0 && b.shape_dirs.rows() != 3 * V)
    fail("shape blend shapes have " + std::to_string(b.shape_dirs.rows()) + " rows (expected 3×" + std::to_string(V) +
         ")");
  if (!b.shape_names.empty() && static_cast<Eigen::Index>(b.shape_names.size()) != b.shape_dirs.cols())
    fail("shape names do not match the shape blend shapes");
  if (b.pose_dirs.size() > 0 && (b.pose_dirs.rows() != 3 * V || b.pose_dirs.cols() != 9 * (J - 1)))
    fail("pose blend shapes are " + std::to_string(b.pose_dirs.rows()) + "×" + std::to_string(b.pose_dirs.cols()) +
         " (expected " + std::to_string(3 * V) + "×" + std::to_string(9 * (J - 1)) + ")");
  for (const auto& [name, index] : b.sites)
    if (index < 0 || index >= V)
      fail("site '" + name + "' vertex " + std::to_string(index) + " out of range (expected 0.." +
           std::to_string(V - 1) + ")");
}

}  // namespace imuposer
