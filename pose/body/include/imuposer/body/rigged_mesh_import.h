// Rigged meshes (glTF/GLB, FBX, Collada, … anything assimp reads with bones) → a body model in SMPL's
// schema, through a JSON joint-name map:
//
//   {"joints": {"pelvis": "Hips", "left_hip": "LeftUpLeg", ...},  all 24 SMPL names → source bone names
//    "scale": 0.01,        metres per source unit (default 1)
//    "up": "z"}            the source's up axis, "y" (default) or "z" (rotated −90° about X into Y-up)
//
// Weights of bones not in the map fold into their nearest mapped ancestor; vertices without weights
// follow the pelvis. Joint positions come from the bind pose; the regressor is fitted over the skin.
// The result is re-posed into SMPL's T-pose (see rest_pose_alignment.h).
#pragma once
#include <string>

#include "imuposer/body/body_model.h"

namespace imuposer {

// Throws InputError naming the file (and map key) that is missing, unreadable or inconsistent.
BodyModel import_rigged_mesh(const std::string& mesh_path, const std::string& map_path);

}  // namespace imuposer
