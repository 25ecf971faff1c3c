cmake_minimum_required(VERSION 3.25)
project(imuposer VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(IMUPOSER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IMUPOSER_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(IMUPOSER_BUILD_TESTS "Build the unit tests" ON)
option(IMUPOSER_BUILD_BENCH "Build the benchmarks" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(IMUPOSER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(IMUPOSER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IMUPOSER_FUZZ needs clang (configure with CXX=clang++)")
  endif()
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

# Where tests and benchmarks look for the shared open data (absent: they skip).
set(IMUPOSER_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Open data folder (see shared/data/README.md)")

add_subdirectory(pose)
add_subdirectory(cli)
if(IMUPOSER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(IMUPOSER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IMUPOSER_BUILD_BENCH AND NOT IMUPOSER_SANITIZE)
  add_subdirectory(bench)
endif()
