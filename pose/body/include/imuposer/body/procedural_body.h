// The project's own default body: an artist's-mannequin-like adult (≈1.70 m) in SMPL's schema and
// rest pose (T-pose, arms horizontal), made from tapered volumes blended into one smooth, closed skin.
// Deterministic: the same build gives the same body, bit for bit.
#pragma once
#include "imuposer/body/body_model.h"

namespace imuposer {

struct ProceduralBodyOptions {
  double grid_spacing = 0.017;  // metres; sets the vertex count (~8k at the default)
  int relax_iterations = 3;     // tangential smoothing passes after meshing
  int weight_iterations = 12;   // skinning-weight diffusion steps
};

// SMPL's 24 rest joint positions of the procedural body (metres, feet on y = 0).
Vertices procedural_rest_joints();

BodyModel generate_procedural_body(const ProceduralBodyOptions& options = {});

}  // namespace imuposer
