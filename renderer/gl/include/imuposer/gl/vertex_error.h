// Per-vertex error between a predicted and a ground-truth mesh of the same topology.
#pragma once
#include <Eigen/Core>

#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/gl/colour_map.h"

namespace imuposer {

// predicted, truth  #V × 3 posed vertices (metres); predicted_root, truth_root: each mesh's root joint.
// Returns #V Euclidean distances after moving `predicted` so its root lies on the truth's (root-aligned).
Eigen::VectorXd vertex_error(const Vertices& predicted, const Eigen::Vector3d& predicted_root, const Vertices& truth,
                             const Eigen::Vector3d& truth_root);

// #V × 3 sRGB colours of `errors` through `map` over [lo, hi] metres.
Eigen::MatrixX3f error_colours(const Eigen::VectorXd& errors, ColourMap map, double lo, double hi);

}  // namespace imuposer
