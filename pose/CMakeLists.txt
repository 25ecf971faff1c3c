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
)
add_library(imuposer::pose ALIAS imuposer_pose)
target_include_directories(imuposer_pose PUBLIC include PRIVATE src)
target_link_libraries(imuposer_pose
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::LIBZIP assimp::assimp)
# The default body is embedded in the library (.incbin), so the programs run with no asset path.
set(IMUPOSER_DEFAULT_BODY "${CMAKE_SOURCE_DIR}/assets/bodies/default_body.npz")
if(EXISTS "${IMUPOSER_DEFAULT_BODY}")
  set_source_files_properties(src/default_body.cpp PROPERTIES
    COMPILE_DEFINITIONS "IMUPOSER_DEFAULT_BODY_PATH=\"${IMUPOSER_DEFAULT_BODY}\""
    OBJECT_DEPENDS "${IMUPOSER_DEFAULT_BODY}")
else()
  message(WARNING "No ${IMUPOSER_DEFAULT_BODY}: building without an embedded default body")
endif()
