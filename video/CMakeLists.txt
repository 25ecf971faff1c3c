# Video files: H.264/MP4 encoding and decoding through libav, PNG sequences.
add_library(imuposer_video
  src/video_writer.cpp
  src/video_reader.cpp
)
add_library(imuposer::video ALIAS imuposer_video)
target_include_directories(imuposer_video PUBLIC include PRIVATE src)
target_link_libraries(imuposer_video PUBLIC imuposer::renderer PRIVATE PkgConfig::LIBAV)
