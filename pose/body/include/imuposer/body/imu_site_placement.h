// Places the named IMU sites on a body in SMPL's rest pose from its joints: the top of each wrist
// (the watch face, +Y in the palm-down T-pose), the front thigh pocket, the scalp, the back of the pelvis.
#pragma once
#include <map>
#include <string>

#include "imuposer/body/body_model.h"

namespace imuposer {

// V  #V × 3 rest vertices;  J  24 × 3 SMPL rest joints. Returns site name → nearest vertex index to
// each site's target point (lowest index on ties).
std::map<std::string, int> place_imu_sites(const Vertices& V, const Vertices& J);

}  // namespace imuposer
