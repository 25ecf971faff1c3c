# Configures two parts with cmake/Parts.cmake's check: `body` linking `core` (down) must configure;
# with -DLINK_UPWARD=ON, `core` also links `body` (up) and the configure step must fail naming both.
cmake_minimum_required(VERSION 3.25)
project(part_dependencies LANGUAGES NONE)
option(LINK_UPWARD "core links body" OFF)
include(${IMUPOSER_SOURCE_DIR}/cmake/Parts.cmake)
imuposer_part(core INTERFACE)
imuposer_part(body INTERFACE)
target_link_libraries(imuposer_body INTERFACE imuposer::core)
if(LINK_UPWARD)
  # Hidden in a generator expression, as a configuration-specific link would be.
  target_link_libraries(imuposer_core INTERFACE $<$<CONFIG:Release>:imuposer::body>)
endif()
imuposer_check_part_dependencies()
