// Scenes of posed bodies as the snapshot command and the golden tests draw them.
#pragma once
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/body/pose.h"
#include "imuposer/gl/colour_map.h"
#include "imuposer/gl/scene.h"

namespace imuposer {

// Poses `body` once per pose and lays the results out side by side, left to right as seen from
// `view` (0.25 m apart, the row centred on x = z = 0), then frames them with the view's camera.
// colours: per body, #V × 3 sRGB or empty (the material). `body` must outlive the scene.
Scene compose_bodies(const BodyModel& body, const std::vector<Pose>& poses,
                     const std::vector<Eigen::MatrixX3f>& colours, View view, double aspect);

// The truth (left, material colour) beside the prediction (right), the prediction coloured by its
// root-aligned per-vertex error against the truth through `map` over [lo, hi] metres.
Scene compose_error_pair(const BodyModel& body, const Pose& predicted, const Pose& truth, ColourMap map, double lo,
                         double hi, View view, double aspect);

// World mode (issue 31): the truth and the prediction each posed at its own root translation, the truth moved
// `offset_m` to the image-left of `view` and the prediction as far to the right (side by side while they walk
// the same path), the prediction coloured as compose_error_pair colours it; the floor at y = 0 (lower only under a
// body that goes lower), its checker fixed to the world. The camera frames this frame alone (comparison videos replace
// it).
Scene compose_world_pair(const BodyModel& body, const Pose& predicted, const Pose& truth, ColourMap map, double lo,
                         double hi, View view, double aspect, double offset_m = 0.45);

}  // namespace imuposer
