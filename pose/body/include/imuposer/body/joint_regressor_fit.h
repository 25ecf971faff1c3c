// Joint regressor rows fitted to known joint positions, for bodies whose rig gives joint positions
// but no regressor (the procedural body, MakeHuman whose joint helpers are not skin, assimp rigs).
#pragma once
#include <vector>

#include "imuposer/body/body_model.h"

namespace imuposer {

// For each joint j, candidate vertices are those whose skinning weights mix j and its parent (or,
// for the root, j and a child) — the ring of skin around the joint, each ≥ `mix`. The row is the
// affine combination of the candidates closest to uniform that reproduces joints.row(j)
// (regularized least norm), so shape changes of the ring move the joint with it.
//
// V        #V × 3 rest vertices;  weights #V × #J;  parents #J;  joints #J × 3 target positions
// returns  #J × #V regressor; each row sums to 1
SparseRows fit_joint_regressor(const Vertices& V, const SparseRows& weights, const std::vector<int>& parents,
                               const Vertices& joints, double mix = 0.1);

}  // namespace imuposer
