// MakeHuman (CC0) base mesh + default rig → a body model in SMPL's schema.
//
// Reads DIR/base.obj (only the `body` group, the skin), DIR/default.mhskel (163 bones; joints as
// means of vertex indices), DIR/default_weights.mhw and every DIR/targets/**.target (as shape blend
// shapes, one beta each, named by their path). Decimetres become metres. The 163 bones map onto SMPL's
// 24 joints (table in the source); weights of unmapped bones fold into their nearest mapped ancestor
// (fingers into the hand, toes into the foot). MakeHuman's joint definitions point at helper
// geometry, not skin, so each SMPL joint's position is its vertex mean and the regressor row is fitted
// over the skin to reproduce it. Finally the A-pose is re-posed into SMPL's T-pose.
#pragma once
#include <string>

#include "imuposer/body/body_model.h"

namespace imuposer {

// Throws InputError naming the file (and line or key) that is missing or malformed.
BodyModel import_makehuman(const std::string& dir);

}  // namespace imuposer
