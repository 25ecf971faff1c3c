# Torch-free scoring: the model's input/output layouts, the paper's metrics, results.json, joint-rotation
# refinement. What `render`, `figure` and reports need without loading libtorch.
imuposer_part(scoring
  src/model_input.cpp
  src/metrics.cpp
  src/results.cpp
  src/refinement.cpp
  src/prediction_folder.cpp
  src/mean_pose.cpp
  src/root_motion.cpp
  src/root_metrics.cpp
  src/regression_gate.cpp
)
target_link_libraries(imuposer_scoring PUBLIC imuposer::imu)
