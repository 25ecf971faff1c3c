// Re-posing a 24-joint body into SMPL's rest pose (T-pose: arms horizontal, legs straight down), so
// that the same joint rotations give the same pose on every body. Used for bodies modelled in an
// A-pose (MakeHuman) or any other rest pose (assimp rigs).
#pragma once
#include <string>

#include "imuposer/body/body_model.h"

namespace imuposer {

// Rotates the shoulders, elbows and wrists so each arm bone points along ±X (left +X), and the hips
// and knees so each leg bone points along −Y (minimal rotations: no twist is added). The skinned result
// becomes the new template; shape blend shapes are rotated with their vertices; the joint regressor
// is re-fitted to the re-posed joints. `body` must have SMPL's 24 joints.
void align_to_smpl_rest_pose(BodyModel& body);

// The last steps of every importer: validate (errors name `what`), re-pose into the T-pose, place
// the IMU sites (imu_site_placement.h), validate again.
void finish_imported_body(BodyModel& body, const std::string& what);

}  // namespace imuposer
