find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(imuposer_tests
  core/image_test.cpp
  core/npy_test.cpp
  core/option_error_test.cpp
  core/npz_test.cpp
  core/pickle_test.cpp
  core/rotation_test.cpp
  core/text_file_test.cpp
  core/held_temporary_test.cpp
  body/body_model_io_test.cpp
  body/forward_kinematics_test.cpp
  body/makehuman_import_test.cpp
  body/mesh_export_test.cpp
  body/pose_file_test.cpp
  body/procedural_body_test.cpp
  body/body_family_test.cpp
  body/rigged_mesh_import_test.cpp
  body/skinning_test.cpp
  motion/heading_test.cpp
  motion/sample_clips_test.cpp
  motion/keyframe_motion_test.cpp
  motion/motion_import_test.cpp
  imu/device_model_test.cpp
  imu/device_noise_test.cpp
  imu/dip_imu_test.cpp
  imu/imu_synthesis_test.cpp
  imu/tempo_test.cpp
  imu/placement_test.cpp
  imu/training_data_test.cpp
  scoring/metrics_test.cpp
  scoring/model_input_test.cpp
  scoring/refinement_test.cpp
  scoring/prediction_folder_test.cpp
  scoring/regression_gate_test.cpp
  scoring/root_motion_test.cpp
  scoring/root_metrics_test.cpp
  model/eigen_pose_network_test.cpp
  model/evaluation_test.cpp
  model/pose_model_test.cpp
  model/training_test.cpp
  model/root_network_test.cpp
  gl/renderer_test.cpp
  gl/shading_test.cpp
  video/video_test.cpp
  figures/comparison_video_test.cpp
  figures/methods_video_test.cpp
  figures/compositor_test.cpp
  figures/figures_test.cpp
  report/report_test.cpp
  live/packet_test.cpp
  live/device_tracker_test.cpp
  live/calibration_test.cpp
  live/device_stream_test.cpp
  live/live_poser_test.cpp
  live/tracking_study_test.cpp
  live/placement_classifier_test.cpp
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
target_link_libraries(imuposer_tests PRIVATE imuposer::report imuposer::live_pose GTest::gtest_main nlohmann_json::nlohmann_json assimp::assimp PkgConfig::LIBZIP)
set(test_definitions
  IMUPOSER_SHARED_DATA_DIR="${IMUPOSER_SHARED_DATA}"
  IMUPOSER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  IMUPOSER_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_compile_definitions(imuposer_tests PRIVATE ${test_definitions})
target_compile_definitions(imuposer_torchscript_test PRIVATE ${test_definitions})
gtest_discover_tests(imuposer_tests DISCOVERY_TIMEOUT 60)

add_executable(write_test_motions write_test_motions.cpp)
target_link_libraries(write_test_motions PRIVATE Eigen3::Eigen)
add_dependencies(imuposer_tests write_test_motions)

add_test(NAME cli.body_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/body_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.render_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/render_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.dataset_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/dataset_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.live_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/live_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.live_hostile
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/live_hostile_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.motion_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/motion_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.demo
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/demo_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.model_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/model_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.scale_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/scale_commands_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm_test.sh $<TARGET_FILE:imuposer> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# Label `cli`: the tests of the imuposer command. .ci/run runs them in the release build only and the
# unit tests again under the sanitizers (`ctest -LE cli` on a build of the imuposer_tests target).
set_tests_properties(cli.body_commands cli.render_commands cli.dataset_commands cli.live_commands cli.live_hostile
  cli.motion_commands cli.demo cli.model_commands cli.scale_commands cli.slurm PROPERTIES LABELS cli)

# cmake/Parts.cmake refuses a link against the data flow: a downward link configures, an upward one
# fails with a message naming both parts (a fresh configure of tests/cmake/part_dependencies each).
set(part_dependencies_dir ${CMAKE_CURRENT_SOURCE_DIR}/cmake/part_dependencies)
add_test(NAME cmake.part_dependencies_down_configure
  COMMAND ${CMAKE_COMMAND} -S ${part_dependencies_dir} -B ${CMAKE_CURRENT_BINARY_DIR}/part_dependencies_down
          -DIMUPOSER_SOURCE_DIR=${CMAKE_SOURCE_DIR} -DLINK_UPWARD=OFF)
add_test(NAME cmake.part_dependencies_up_refused
  COMMAND ${CMAKE_COMMAND} -S ${part_dependencies_dir} -B ${CMAKE_CURRENT_BINARY_DIR}/part_dependencies_up
          -DIMUPOSER_SOURCE_DIR=${CMAKE_SOURCE_DIR} -DLINK_UPWARD=ON)
set_tests_properties(cmake.part_dependencies_up_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "imuposer_core \\(level 0\\) links imuposer_body \\(level 1\\)")
