// Smooth skinning weights from a hard per-vertex joint assignment, by diffusion over the mesh's
// edges (so weights spread along the skin, never across a gap between two limbs).
#pragma once
#include <vector>

#include "imuposer/body/body_model.h"

namespace imuposer {

// V, F            mesh (#V × 3, #F × 3)
// joint_of        #V initial joint of each vertex
// joint_count     #J
// iterations      Jacobi steps of w ← ½ w + ½ mean(w of neighbours); spread ≈ edge length · √(iterations/2)
// max_influences  per vertex, the largest weights kept (then renormalized to sum to 1)
// min_weight      smaller weights are dropped first (keeps the blend local to each joint)
// returns         #V × #J sparse weights, rows summing to 1
SparseRows diffuse_skinning_weights(const Vertices& V, const Faces& F, const std::vector<int>& joint_of,
                                    int joint_count, int iterations, int max_influences = 4, double min_weight = 0.02);

// Each vertex's neighbours through the faces, sorted, without duplicates.
std::vector<std::vector<int>> vertex_neighbours(int vertex_count, const Faces& F);

}  // namespace imuposer
