add_executable(imuposer
  main.cpp
  body_info.cpp
  body_generate.cpp
  body_proportions.cpp
  body_convert.cpp
  body_export.cpp
  snapshot.cpp
  imgdiff.cpp
  combos.cpp
  motion_info.cpp
  motion_import.cpp
  dataset_import.cpp
  synth.cpp
  render.cpp
  figure.cpp
)
# No libtorch here: `render` and `figure` score and draw through the torch-free libraries.
target_link_libraries(imuposer PRIVATE imuposer::figures CLI11::CLI11 nlohmann_json::nlohmann_json)

# The pose-model commands, linked with libtorch; `imuposer train|predict|eval|model` execs it.
add_executable(imuposer-model
  model_main.cpp
  train.cpp
  predict.cpp
  eval.cpp
  model_convert.cpp
  report.cpp
  demo.cpp
  live.cpp
  live_view.cpp
  live_replay.cpp
  live_study.cpp
  live_placement.cpp
  endpoint.cpp
)
# The live view's page is embedded (.incbin): `imuposer live --view` serves it with no asset path.
imuposer_embed_file(live_view.cpp IMUPOSER_LIVE_VIEW_PATH "${CMAKE_SOURCE_DIR}/assets/live/view.html")
target_link_libraries(imuposer-model PRIVATE imuposer::report imuposer::live_pose CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(imuposer imuposer-model)
