# Files and values every part uses: errors, text/binary files and atomic writes, file locks, npy/npz,
# Python pickles (bounded, allow-listed), embedded files, rotations, Image and PNG I/O.
imuposer_part(core
  src/npy.cpp
  src/npz.cpp
  src/pickle.cpp
  src/zip_reader.cpp
  src/rotation.cpp
  src/text_file.cpp
  src/printable_text.cpp
  src/file_lock.cpp
  src/shard.cpp
  src/digest.cpp
  src/held_temporary.cpp
  src/image.cpp
  src/image_io.cpp
  src/image_diff.cpp
)
target_include_directories(imuposer_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIR})
target_link_libraries(imuposer_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::LIBZIP ZLIB::ZLIB ${OpenCV_LIBS})
