# Bodies in SMPL's schema: the body model and its I/O, the default body, builders (procedural,
# MakeHuman, rigged meshes), kinematics, skinning, pose files, mesh export.
imuposer_part(body
  src/smpl_skeleton.cpp
  src/body_model.cpp
  src/body_model_io.cpp
  src/body_digest.cpp
  src/default_body.cpp
  src/forward_kinematics.cpp
  src/skinning.cpp
  src/pose_file.cpp
  src/joint_regressor_fit.cpp
  src/implicit_body.cpp
  src/surface_nets.cpp
  src/skinning_weights_diffusion.cpp
  src/procedural_body.cpp
  src/body_family.cpp
  src/imu_site_placement.cpp
  src/rest_pose_alignment.cpp
  src/makehuman_import.cpp
  src/rigged_mesh_import.cpp
  src/mesh_export.cpp
)
target_link_libraries(imuposer_body PUBLIC imuposer::core PRIVATE assimp::assimp)
# The default body is embedded in the library (.incbin), so the programs run with no asset path.
imuposer_embed_file(src/default_body.cpp IMUPOSER_DEFAULT_BODY_PATH "${CMAKE_SOURCE_DIR}/assets/bodies/default_body.npz")
