# The pose model: network (libtorch, CPU), model files, training, inference.
find_package(Torch REQUIRED)
add_library(imuposer_model
  src/pose_model.cpp
  src/training.cpp
  src/evaluation.cpp
  src/motion_estimator.cpp
  src/default_model.cpp
  src/eigen_pose_network.cpp
  src/lstm_step.cpp
)
add_library(imuposer::model ALIAS imuposer_model)
target_include_directories(imuposer_model PUBLIC include PRIVATE src)
target_link_libraries(imuposer_model
  PUBLIC imuposer::pose imuposer::scoring
  PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
# The shipped model is embedded (.incbin) when present, so `predict`/`eval` need no --model.
imuposer_embed_file(src/default_model.cpp IMUPOSER_DEFAULT_MODEL_PATH "${CMAKE_SOURCE_DIR}/assets/models/imuposer_default.npz")
