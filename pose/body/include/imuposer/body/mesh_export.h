// Mesh export through assimp (PLY, OBJ, binary glTF) with per-vertex colours.
#pragma once
#include <string>
#include <vector>

#include "imuposer/body/body_model.h"

namespace imuposer {

enum class MeshFormat { ply, obj, glb };

// The format for `path`'s extension; throws InputError naming the path for any other extension.
MeshFormat mesh_format_for_path(const std::string& path);

using Colours = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;  // #V × RGBA in [0, 1]

Colours uniform_colours(int vertex_count);
// Each vertex takes the colour of its largest-weight joint (a fixed 24-colour palette, cycled).
Colours joint_colours(const BodyModel& body);

// Writes the mesh atomically: files are made in a temporary folder beside `path` and moved into
// place when assimp has finished (OBJ also writes PATH.mtl). Throws InputError on failure.
void export_mesh(const Vertices& V, const Faces& F, const Colours& colours, const std::string& path, MeshFormat format);

// Writes the rest-pose body with its skeleton and skinning weights (a rigged .glb, or .dae), so it can
// be posed in Blender or read back by import_rigged_mesh with joint names as the map. Atomic like
// export_mesh.
void export_rigged_body(const BodyModel& body, const std::string& path);

}  // namespace imuposer
