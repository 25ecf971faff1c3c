# The pose model: network (libtorch, CPU, behind PoseModel's pimpl), model files, training, inference.
find_package(Torch REQUIRED)
imuposer_part(model
  src/pose_model.cpp
  src/training.cpp
  src/evaluation.cpp
  src/model_digest.cpp
  src/evaluation_shards.cpp
  src/motion_estimator.cpp
  src/default_model.cpp
  src/eigen_pose_network.cpp
  src/lstm_step.cpp
)
target_link_libraries(imuposer_model PUBLIC imuposer::scoring PRIVATE ${TORCH_LIBRARIES})
# The shipped model is embedded (.incbin) when present, so `predict`/`eval` need no --model.
imuposer_embed_file(src/default_model.cpp IMUPOSER_DEFAULT_MODEL_PATH "${CMAKE_SOURCE_DIR}/assets/models/imuposer_default.npz")
