#include "imuposer/gl/scene.h"

#include <limits>

namespace imuposer {

Bounds Scene::bounds() const {
  Bounds b{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
           Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const SceneBody& body : bodies)
    if (body.vertices.rows() > 0) {
      b.lo = b.lo.cwiseMin(body.vertices.colwise().minCoeff().transpose());
      b.hi = b.hi.cwiseMax(body.vertices.colwise().maxCoeff().transpose());
    }
  if (!b.lo.allFinite()) b = {Eigen::Vector3d(-0.5, 0, -0.5), Eigen::Vector3d(0.5, 1.7, 0.5)};
  return b;
}

}  // namespace imuposer
