// Meshing of an implicit surface by surface nets (Gibson 1998): one vertex per grid cell that the
// surface crosses, one quad (two triangles) per crossed grid edge.
//
// Written by hand: the Debian libraries that mesh implicit surfaces (CGAL, OpenVDB) would bring large
// dependencies into the core library for ~100 lines run only by `body generate`. The result is closed
// and watertight when the surface stays inside the grid and is sampled finely enough.
#pragma once
#include <functional>

#include "imuposer/body/body_model.h"

namespace imuposer {

// field    f(p), negative inside, metres
// lo, hi   corners of the sampled box (the surface must lie strictly inside)
// spacing  grid step, metres
// V, F     output mesh; faces wind counter-clockwise seen from outside (f > 0)
void surface_nets(const std::function<double(const Eigen::Vector3d&)>& field, const Eigen::Vector3d& lo,
                  const Eigen::Vector3d& hi, double spacing, Vertices& V, Faces& F);

}  // namespace imuposer
