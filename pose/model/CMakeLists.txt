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
  src/data_parallel.cpp
)
target_link_libraries(imuposer_model PUBLIC imuposer::scoring PRIVATE ${TORCH_LIBRARIES})
# PyTorch's distributed engine (train --world-size): c10d with Gloo, in Debian's libtorch; Gloo's headers
# from libgloo-dev (MACHINE-NOTES).
set_source_files_properties(src/data_parallel.cpp PROPERTIES COMPILE_DEFINITIONS USE_C10D_GLOO)
# The shipped model is embedded (.incbin) when present, so `predict`/`eval` need no --model.
imuposer_embed_file(src/default_model.cpp IMUPOSER_DEFAULT_MODEL_PATH "${CMAKE_SOURCE_DIR}/assets/models/imuposer_default.npz")
