# libFuzzer targets (clang only): configure with -DIMUPOSER_FUZZ=ON and CXX=clang++.
add_executable(npz_fuzz npz_fuzz.cpp)
target_compile_options(npz_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(npz_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(npz_fuzz PRIVATE imuposer::body)

# Python pickles read as SMPL .pkl bodies (seeds: tests/core/write_test_pickles.py).
add_executable(pickle_fuzz pickle_fuzz.cpp)
target_compile_options(pickle_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(pickle_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(pickle_fuzz PRIVATE imuposer::body)

# Writes a small seed corpus of valid archives (the fuzzer mutates from there).
add_executable(npz_fuzz_seeds npz_fuzz_seeds.cpp)
target_link_libraries(npz_fuzz_seeds PRIVATE imuposer::body)
target_include_directories(npz_fuzz_seeds PRIVATE ${CMAKE_SOURCE_DIR}/tests)

# Motion parsers + retargeting: BVH, and ASF + NUL + AMC (seeds: build/bin/write_test_motions).
foreach(target bvh_fuzz asf_amc_fuzz)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE imuposer::motion)
endforeach()

# Live-mode UDP datagrams (seeds written by .ci/run).
add_executable(packet_fuzz packet_fuzz.cpp)
target_compile_options(packet_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(packet_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(packet_fuzz PRIVATE imuposer::live)
