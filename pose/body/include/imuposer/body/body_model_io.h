// Reading and writing body models as SMPL-layout .npz files (and reading the official SMPL .pkl).
//
// Keys (SMPL's): v_template (V,3), f (F,3), J_regressor (J,V), weights (V,J), kintree_table (2,J),
// optional shapedirs (V,3,B) and posedirs (V,3,9(J−1)). The project adds `imuposer_meta` (uint8, UTF-8
// JSON: name, licence, joint_names, shape_names, sites); files without it (the official SMPL and
// SMPL-H models) get SMPL's joint names and, for the 6,890-vertex SMPL mesh, the paper's IMU sites.
// SMPL-H files (52 joints) are reduced to SMPL's 24 as the official IMUPoser/AMASS code does: hand
// joints 22 and 37 fill slots 22 and 23, and the weights of the other finger joints fold into them.
#pragma once
#include <cstdint>
#include <span>
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/core/npz.h"

namespace imuposer {

BodyModel body_model_from_npz(const NpzArchive& archive, const std::string& what);
NpzArchive body_model_to_npz(const BodyModel& body);

// Throws InputError naming the path (and key) on any problem; the result passes validate_body_model.
// A .pkl path is read as the official SMPL model pickle (body_model_from_pickle), anything else as .npz.
BodyModel load_body_model(const std::string& path);
// The official SMPL model .pkl (basicModel_{f,m,neutral}_lbs_10_207_0_v1.0.0.pkl, SMPL_{MALE,FEMALE,NEUTRAL}.pkl,
// Python 2 pickles with chumpy and scipy.sparse values; SMPL-H .pkl too): the same keys as the .npz.
BodyModel body_model_from_pickle(const std::string& path);
void save_body_model(const BodyModel& body, const std::string& path);

// The procedural default body embedded in the library (assets/bodies/default_body.npz at build time).
BodyModel load_default_body();
// `path` if non-empty, else the default body.
BodyModel load_body_or_default(const std::string& path);

// The embedded default body's bytes (empty when the build had none).
std::span<const std::uint8_t> embedded_default_body_bytes();

}  // namespace imuposer
