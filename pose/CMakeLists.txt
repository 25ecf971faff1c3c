add_library(imuposer_pose
  src/npy.cpp
  src/npz.cpp
  src/rotation.cpp
  src/smpl_skeleton.cpp
  src/body_model.cpp
  src/body_model_io.cpp
  src/default_body.cpp
  src/forward_kinematics.cpp
  src/skinning.cpp
  src/pose_file.cpp
  src/amass_frame.cpp
  src/device_model.cpp
  src/motion.cpp
  src/imu_synthesis.cpp
  src/device_noise.cpp
  src/training_data.cpp
  src/joint_regressor_fit.cpp
  src/implicit_body.cpp
  src/surface_nets.cpp
  src/skinning_weights_diffusion.cpp
  src/procedural_body.cpp
  src/imu_site_placement.cpp
  src/rest_pose_alignment.cpp
  src/makehuman_import.cpp
  src/rigged_mesh_import.cpp
  src/mesh_export.cpp
  src/token_lines.cpp
  src/skeleton_clip.cpp
  src/bvh_reader.cpp
  src/asf_amc_reader.cpp
  src/retarget_map.cpp
  src/retarget.cpp
  src/motion_import.cpp
  src/keyframe_motion.cpp
  src/text_file.cpp
  src/file_lock.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shipped_maps.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/sample_motions.cpp
)
add_library(imuposer::pose ALIAS imuposer_pose)
target_include_directories(imuposer_pose PUBLIC include PRIVATE src)
target_link_libraries(imuposer_pose
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::LIBZIP ZLIB::ZLIB assimp::assimp)
# The default body is embedded in the library (.incbin), so the programs run with no asset path.
imuposer_embed_file(src/default_body.cpp IMUPOSER_DEFAULT_BODY_PATH "${CMAKE_SOURCE_DIR}/assets/bodies/default_body.npz")

# The shipped joint maps and the keyframed sample motions are compiled in as strings, so `motion
# import` and `demo` need no asset path at run time.
imuposer_embed_texts(${CMAKE_CURRENT_BINARY_DIR}/shipped_maps.cpp shipped_retarget_map_texts "${CMAKE_SOURCE_DIR}/assets/maps/*.json")
imuposer_embed_texts(${CMAKE_CURRENT_BINARY_DIR}/sample_motions.cpp sample_motion_texts "${CMAKE_SOURCE_DIR}/samples/motions/*.json")
