# Motion: the SMPL-parameter sequence, AMASS frames, skeleton clips and their readers (BVH, ASF/AMC),
# joint maps and retargeting onto SMPL, keyframed motions, resampling.
imuposer_part(motion
  src/motion.cpp
  src/heading.cpp
  src/prediction_file.cpp
  src/plausible_values.cpp
  src/amass_frame.cpp
  src/skeleton_clip.cpp
  src/token_lines.cpp
  src/bvh_reader.cpp
  src/asf_amc_reader.cpp
  src/retarget_map.cpp
  src/retarget.cpp
  src/motion_import.cpp
  src/keyframe_motion.cpp
  src/sample_clips.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/sample_clip_files.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shipped_maps.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/sample_motions.cpp
)
target_link_libraries(imuposer_motion PUBLIC imuposer::body)
# The shipped joint maps and the keyframed sample motions are compiled in as strings, so `motion
# import` and `demo` need no asset path at run time.
imuposer_embed_texts(${CMAKE_CURRENT_BINARY_DIR}/shipped_maps.cpp shipped_retarget_map_texts "${CMAKE_SOURCE_DIR}/assets/maps/*.json")
imuposer_embed_texts(${CMAKE_CURRENT_BINARY_DIR}/sample_motions.cpp sample_motion_texts "${CMAKE_SOURCE_DIR}/samples/motions/*.json")
# The real motion-capture sample clips (`demo`'s sequences), embedded by .incbin.
imuposer_embed_files(${CMAKE_CURRENT_BINARY_DIR}/sample_clip_files.cpp sample_clip_files "${CMAKE_SOURCE_DIR}/samples/mocap/*.npz")
