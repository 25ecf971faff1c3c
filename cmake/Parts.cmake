# The libraries ("parts") and the one direction their dependencies may go: data flows up the levels,
# and a part may link only parts on a strictly lower level. The level table below is the only place
# that says so; imuposer_check_part_dependencies() (called at the end of the top-level
# CMakeLists.txt) reads every part's link libraries and refuses an upward or sideways link at
# configure time (tests/cmake/part_dependencies proves it does).
#
#   level 0  core             errors, files and locks, npy/npz, embedded files, Image and PNG I/O
#   level 1  body  video      body model, kinematics, skinning, builders | MP4/PNG video files
#   level 2  motion  gl       motion, readers, retargeting | off-screen GL rendering of bodies
#   level 3  imu              virtual IMUs, device model, noise, training shards
#   level 4  scoring  live    model input, metrics, results.json, refinement (no libtorch) | live
#                             mode without the network: UDP messages, device tracking, calibration, clock
#   level 5  model  figures   the libtorch network | compositor, comparison videos, figures: on one
#                             level, so the figures (and `render`, `figure`) can never pull libtorch in
#   level 6  report  live_pose  sequences × combinations predicted, rendered and summarized | the
#                             live system per tick: tracking → online network → refinement
set(IMUPOSER_PART_LEVELS core=0 body=1 video=1 motion=2 gl=2 imu=3 scoring=4 live=4 model=5 figures=5 report=6 live_pose=6)

# imuposer_part(NAME [STATIC|INTERFACE] SOURCES...): library imuposer_NAME (alias imuposer::NAME) with
# public headers in include/imuposer/NAME/ and private ones in src/, on NAME's level.
function(imuposer_part name)
  set(level "")
  foreach(entry IN LISTS IMUPOSER_PART_LEVELS)
    if(entry MATCHES "^${name}=([0-9]+)$")
      set(level ${CMAKE_MATCH_1})
    endif()
  endforeach()
  if(level STREQUAL "")
    message(FATAL_ERROR "imuposer_part(${name}): no level for '${name}' in IMUPOSER_PART_LEVELS (cmake/Parts.cmake)")
  endif()
  add_library(imuposer_${name} ${ARGN})
  add_library(imuposer::${name} ALIAS imuposer_${name})
  if("${ARGN}" STREQUAL "INTERFACE")
    target_include_directories(imuposer_${name} INTERFACE include)
  else()
    target_include_directories(imuposer_${name} PUBLIC include PRIVATE src)
  endif()
  set_property(TARGET imuposer_${name} PROPERTY IMUPOSER_LEVEL ${level})
  set_property(GLOBAL APPEND PROPERTY IMUPOSER_PARTS imuposer_${name})
endfunction()

# Fails the configure step when a part links a part on its own level or above.
function(imuposer_check_part_dependencies)
  get_property(parts GLOBAL PROPERTY IMUPOSER_PARTS)
  foreach(part IN LISTS parts)
    get_target_property(level ${part} IMUPOSER_LEVEL)
    get_target_property(type ${part} TYPE)
    set(links "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${part} LINK_LIBRARIES)
      if(direct)
        list(APPEND links ${direct})
      endif()
    endif()
    get_target_property(interface ${part} INTERFACE_LINK_LIBRARIES)
    if(interface)
      list(APPEND links ${interface})
    endif()
    # Every part name in an entry counts, also inside generator expressions ($<LINK_ONLY:…>,
    # $<$<CONFIG:…>:…>, $<BUILD_INTERFACE:…>, …); CMake's ::@(…) directory markers name none.
    set(deps "")
    foreach(entry IN LISTS links)
      string(REGEX MATCHALL "imuposer(_|::)[A-Za-z0-9_]+" names "${entry}")
      list(APPEND deps ${names})
    endforeach()
    foreach(dep IN LISTS deps)
      if(NOT TARGET "${dep}")
        continue()
      endif()
      get_target_property(aliased "${dep}" ALIASED_TARGET)
      if(aliased)
        set(dep ${aliased})
      endif()
      get_target_property(dep_level "${dep}" IMUPOSER_LEVEL)
      if(dep_level STREQUAL "dep_level-NOTFOUND")
        continue()  # not a part (Eigen, libtorch, ...)
      endif()
      if(NOT dep_level LESS level)
        message(SEND_ERROR "${part} (level ${level}) links ${dep} (level ${dep_level}): a part may link only parts on a lower level (cmake/Parts.cmake)")
      endif()
    endforeach()
  endforeach()
endfunction()
