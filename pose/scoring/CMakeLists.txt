# Torch-free scoring: the model's input/output layouts, the paper's metrics, results.json, joint-rotation
# refinement. What `render`, `figure` and reports need without loading libtorch.
add_library(imuposer_scoring
  src/model_input.cpp
  src/metrics.cpp
  src/results.cpp
  src/refinement.cpp
)
add_library(imuposer::scoring ALIAS imuposer_scoring)
target_include_directories(imuposer_scoring PUBLIC include)
target_link_libraries(imuposer_scoring PUBLIC imuposer::pose PRIVATE nlohmann_json::nlohmann_json)
