find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(imuposer_tests
  pose/npy_test.cpp
  pose/npz_test.cpp
  pose/text_file_test.cpp
  pose/rotation_test.cpp
  pose/forward_kinematics_test.cpp
  pose/skinning_test.cpp
  pose/body_model_io_test.cpp
  pose/pose_file_test.cpp
  pose/procedural_body_test.cpp
  pose/makehuman_import_test.cpp
  pose/rigged_mesh_import_test.cpp
  pose/mesh_export_test.cpp
  pose/device_model_test.cpp
  pose/imu_synthesis_test.cpp
  pose/device_noise_test.cpp
  pose/training_data_test.cpp
  pose/motion_import_test.cpp
  model/pose_model_test.cpp
  model/eigen_pose_network_test.cpp
  renderer/golden_test.cpp
  renderer/shading_test.cpp
  renderer/image_test.cpp
  video/video_test.cpp
  report/composed_frame_test.cpp
  report/report_test.cpp
  report/compositor_test.cpp
  report/figures_test.cpp
  pose/keyframe_motion_test.cpp
)
target_include_directories(imuposer_tests PRIVATE .)
# torchscript_test writes odd modules with libtorch's script compiler: only it gets torch's compile
# flags (the rest of the tests stay light); the test binary links torch without them.
find_package(Torch REQUIRED)
add_library(imuposer_torchscript_test OBJECT model/torchscript_test.cpp)
target_include_directories(imuposer_torchscript_test PRIVATE .)
target_link_libraries(imuposer_torchscript_test PRIVATE ${TORCH_LIBRARIES} imuposer::model GTest::gtest)
target_sources(imuposer_tests PRIVATE $<TARGET_OBJECTS:imuposer_torchscript_test>)
set(torch_link_only ${TORCH_LIBRARIES})
list(TRANSFORM torch_link_only REPLACE "^(.+)$" "$<LINK_ONLY:\\1>")
target_link_libraries(imuposer_tests PRIVATE ${torch_link_only})
target_link_libraries(imuposer_tests PRIVATE imuposer::pose imuposer::model imuposer::renderer imuposer::video imuposer::report GTest::gtest_main nlohmann_json::nlohmann_json assimp::assimp PkgConfig::LIBZIP)
set(test_definitions
  IMUPOSER_SHARED_DATA_DIR="${IMUPOSER_SHARED_DATA}"
  IMUPOSER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  IMUPOSER_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_compile_definitions(imuposer_tests PRIVATE ${test_definitions})
target_compile_definitions(imuposer_torchscript_test PRIVATE ${test_definitions})
gtest_discover_tests(imuposer_tests DISCOVERY_TIMEOUT 60)

add_executable(write_test_motions write_test_motions.cpp)
add_dependencies(imuposer_tests write_test_motions)

add_test(NAME cli.body_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/body_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.render_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/render_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.motion_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/motion_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
# The whole demo (96 items, ~75 s in a release build): not repeated under the sanitizers, where the
# 24-item report test covers the same code (Report.TwentyFourItems…).
if(NOT IMUPOSER_SANITIZE)
  add_test(NAME cli.demo
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/demo_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
endif()
add_test(NAME cli.model_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/model_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
