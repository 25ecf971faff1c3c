# Video files: H.264/MP4 encoding and decoding through libav, PNG sequences.
imuposer_part(video
  src/video_writer.cpp
  src/video_reader.cpp
)
target_link_libraries(imuposer_video PUBLIC imuposer::core PRIVATE PkgConfig::LIBAV)
