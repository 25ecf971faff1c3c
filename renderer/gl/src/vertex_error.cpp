#include "imuposer/gl/vertex_error.h"

#include <stdexcept>

namespace imuposer {

Eigen::VectorXd vertex_error(const Vertices& predicted, const Eigen::Vector3d& predicted_root, const Vertices& truth,
                             const Eigen::Vector3d& truth_root) {
  if (predicted.rows() != truth.rows()) throw std::invalid_argument("vertex_error: meshes differ in vertex count");
  const Eigen::RowVector3d shift = (truth_root - predicted_root).transpose();
  return (predicted.rowwise() + shift - truth).rowwise().norm();
}

Eigen::MatrixX3f error_colours(const Eigen::VectorXd& errors, ColourMap map, double lo, double hi) {
  Eigen::MatrixX3f c(errors.size(), 3);
  for (Eigen::Index i = 0; i < errors.size(); ++i) c.row(i) = map_colour(map, errors[i], lo, hi).transpose();
  return c;
}

}  // namespace imuposer
