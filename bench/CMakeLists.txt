find_package(benchmark REQUIRED)
add_executable(skinning_bench skinning_bench.cpp)
target_link_libraries(skinning_bench PRIVATE imuposer::pose benchmark::benchmark)
